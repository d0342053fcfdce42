// deflect transform SCENE [--inverse]: points "x y z" on stdin -> T_all(p) (or
// its inverse) on stdout, 17 significant digits, one point per line.
#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>
#include <vector>

#include "cli/command.h"
#include "core/utf8.h"
#include "scene/scene_loader.h"

namespace deflect::cli {
namespace {

struct TransformArgs {
  SceneArgs scene;
  bool inverse = false;
};

// A point's line is under 100 bytes; this is room for any spacing. Longer
// lines are refused unread: input without newlines (/dev/zero) would
// otherwise be gathered into one line until memory ran out.
constexpr std::size_t kMaxLine = 1 << 16;

enum class LineRead { Line, End, TooLong };

// One line of `in` into `line`, through `buffer` (kMaxLine + 1 bytes).
LineRead read_line(std::istream& in, std::vector<char>& buffer, std::string& line) {
  in.getline(buffer.data(), static_cast<std::streamsize>(buffer.size()));
  const auto got = static_cast<std::size_t>(in.gcount());  // the newline included, when there is one
  if (in.fail()) return got == 0 ? LineRead::End : LineRead::TooLong;
  line.assign(buffer.data(), in.eof() ? got : got - 1);
  return LineRead::Line;
}

int run_transform(const TransformArgs& args) {
  if (names_standard_input(args.scene.scene)) {  // the points come that way
    std::cerr << "deflect: error: transform reads its points on the standard input, so the scene cannot come "
                 "there too; give the scene as a file\n";
    return kExitUsage;
  }
  return report_errors([&] {
    const LoadedScene loaded = load_scene(args.scene.scene, args.scene.load_options(/*film_memory=*/false));
    print_warnings(loaded.warnings);
    const DeflectorField& field = loaded.scene.field;
    std::string line, out;
    std::vector<char> buffer(kMaxLine + 1);
    for (int line_number = 1;; ++line_number) {
      const LineRead read = read_line(std::cin, buffer, line);
      if (read == LineRead::End) break;
      if (read == LineRead::TooLong) {
        std::cout << out << std::flush;
        std::cerr << fmt::format("<stdin>:{}:1: error: the line is longer than {} bytes; expected three numbers "
                                 "'x y z' a line\n",
                                 line_number, kMaxLine);
        return kExitBadInput;
      }
      const auto first = line.find_first_not_of(" \t\r");
      if (first == std::string::npos || line[first] == '#') continue;  // blank lines and comments
      std::istringstream in(line);
      Vec3 p;
      std::string extra;
      const bool ok = (in >> p[0] >> p[1] >> p[2]) && !(in >> extra) && std::isfinite(p[0]) &&
                      std::isfinite(p[1]) && std::isfinite(p[2]);
      if (!ok) {
        std::cout << out << std::flush;  // the points before the bad line are still answered
        // Quoted up to 80 bytes: a bad line may be megabytes long.
        const std::string got = line.substr(first);
        std::cerr << fmt::format("<stdin>:{}:{}: error: expected three finite numbers 'x y z', got '{}'\n",
                                 line_number, first + 1,
                                 valid_utf8(got.size() > 80 ? got.substr(0, 80) + "..." : got));
        return kExitBadInput;
      }
      const Vec3 q = args.inverse ? field.inverse(p) : field.transform(p);
      out += fmt::format("{:.17g} {:.17g} {:.17g}\n", q[0], q[1], q[2]);
      if (out.size() > (1u << 16)) {
        std::cout << out;
        out.clear();
      }
    }
    std::cout << out << std::flush;
    return kExitOk;
  });
}

}  // namespace

Subcommand add_transform_command(CLI::App& parent) {
  auto args = std::make_shared<TransformArgs>();
  auto* app = parent.add_subcommand(
      "transform", "Read points 'x y z' from stdin, print T_all(p) with 17 significant digits");
  add_scene_options(*app, args->scene);
  app->add_flag("--inverse", args->inverse, "Print T_all^-1(p) instead");
  return {app, [args] { return run_transform(*args); }};
}

}  // namespace deflect::cli
