#include "study/study_driver.h"

int main(int argc, char** argv) { return mfstudy::study::Main(argc, argv); }
