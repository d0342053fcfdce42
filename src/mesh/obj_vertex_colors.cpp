#include "mesh/obj_vertex_colors.h"

#include <fstream>
#include <sstream>
#include <string>

namespace deflect {

bool obj_colors_every_vertex(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::string line;
  bool any = false;
  while (std::getline(in, line)) {
    if (line.size() < 2 || line[0] != 'v' || (line[1] != ' ' && line[1] != '\t')) continue;
    // Fields, not numbers: a "nan" colour must reach the importer's check.
    std::istringstream fields(line.substr(2));
    int count = 0;
    for (std::string field; count < 6 && fields >> field;) ++count;
    if (count < 6) return false;
    any = true;
  }
  return any;
}

}  // namespace deflect
