#include "study/app/cli.h"

int main(int argc, char** argv) { return mfstudy::study::Main(argc, argv); }
