#include <fstream>
#include <stdexcept>

#include "study/page/html_page.h"
#include "study/page/page_parts.h"

namespace mfstudy::study {

using nlohmann::json;

void WriteIndexHtml(const json& results, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot write");
  page::WriteHead(results, out);
  for (const std::string& name : page::CaseOrder(results))
    page::WriteCase(name, results.at("cases").at(name), out);
  out << "<h2>Machine</h2><p>" << page::Escape(page::Machine()) << "; "
      << MFSTUDY_LIBRARY_VERSIONS << ".</p>\n</body></html>\n";
  out.close();  // the last buffer is written here: check after it
  if (!out) throw std::runtime_error(path + ": write failed (disk full?)");
}

}  // namespace mfstudy::study
