#include "cli/command.h"

#include <fmt/format.h>

#include <new>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/utf8.h"
#include "image/temporary_file.h"
#include "render/interrupt.h"
#include "scene/json/input_error.h"
#include "scene/scene_limits.h"

namespace deflect::cli {

namespace {

// Options that change how a run goes but not what it writes: the output's
// name, threads, the memory budget, the progress bar, partial writes.
bool leaves_output_unchanged(std::string_view option) {
  for (std::string_view o : {"-o", "--output", "--threads", "--max-memory", "-q", "--quiet", "--write-partial"})
    if (option == o) return true;
  return false;
}
bool takes_a_value(std::string_view option) {
  return option == "-o" || option == "--output" || option == "--threads" || option == "--max-memory";
}

// A word as a POSIX shell reads it back.
std::string shell_quoted(std::string_view word) {
  const bool plain = !word.empty() && word.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                                             "0123456789_-+=/.,:@%") == std::string_view::npos;
  if (plain) return std::string(word);
  std::string quoted = "'";
  for (char c : word) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

}  // namespace

std::string joined_command_line(int argc, char** argv) {
  std::string line = "deflect";  // not argv[0]: where the binary lies says nothing of the output
  for (int k = 1; k < argc; ++k) {
    const std::string_view word = argv[k];
    const std::string_view option = word.substr(0, word.find('='));
    if (leaves_output_unchanged(option)) {
      if (option == word && takes_a_value(option)) ++k;  // "--threads 4", not "--threads=4"
      continue;
    }
    // Short flags run together: "-qo out.png", "-qoout.png", "-oout.png" (-q and -o are all there are, with -h).
    if (word.size() > 2 && word[0] == '-' && word[1] != '-') {
      std::size_t i = 1;
      while (i < word.size() && word[i] == 'q') ++i;
      if (i == word.size()) continue;  // "-qq"
      if (word[i] == 'o') {
        if (i + 1 == word.size()) ++k;  // the name is the next word
        continue;
      }
    }
    line += ' ';
    line += shell_quoted(word);
  }
  return line;
}

std::vector<std::pair<std::string, std::string>> provenance(const std::string& command_line,
                                                            const std::string& scene_json) {
  return {{"Software", std::string("deflect ") + DEFLECT_VERSION},
          {"deflect:version", DEFLECT_VERSION},
          {"deflect:command", command_line},
          {"deflect:scene", scene_json}};
}

void add_scene_options(CLI::App& app, SceneArgs& args) {
  app.add_option("scene", args.scene, "Scene file (JSON, comments allowed; - reads the standard input, whose relative paths are the current folder's)")->required();
  app.add_flag("--allow-foldover", args.allow_foldover,
               "Accept deflectors that break the bound |G| < 0.6495 R (space folds over), with a warning");
  app.add_option("--set", args.overrides,
                 "Override a scene value, e.g. --set deflectors/0/gravity=[0,0.3,0] (repeatable)")
      ->type_name("PATH=JSON")
      ->check(CLI::Validator(
          [](const std::string& s) -> std::string {
            const std::size_t equals = s.find('=');
            if (equals == std::string::npos) return "expected PATH=JSON (no '=')";
            if (equals == 0 || s.compare(0, equals, "/") == 0) return "expected PATH=JSON (no path before '=')";
            return "";
          },
          ""));  // no name: the help would say PATH=JSON:PATH=JSON
  add_max_memory_option(app, args.max_memory);
}

void add_max_memory_option(CLI::App& app, std::uint64_t& bytes) {
  app.add_option_function<std::string>(
         "--max-memory",
         [&bytes](const std::string& text) {
           const auto parsed = parse_memory_size(text);
           if (!parsed) throw CLI::ValidationError("--max-memory", "'" + text + "' is not a size like 512M, 8G or 1.5T");
           bytes = *parsed;
         },
         "Memory budget for the film, volumes, meshes and images; inputs that need more are refused before "
         "loading (default: half of this machine's memory, " +
             format_bytes(static_cast<double>(default_memory_limit())) + ")")
      ->type_name("SIZE");
}

bool would_overwrite(const std::filesystem::path& output, const std::filesystem::path& input) {
  std::error_code ec;
  return std::filesystem::equivalent(output, input, ec) && !ec;
}

int refuse_overwriting_inputs(const std::string& output, const LoadedScene& loaded) {
  for (const std::filesystem::path& input : loaded.inputs)
    if (would_overwrite(output, input)) {
      std::cerr << output << ": error: the output is '" << valid_utf8(input.string())
                << "', a file the scene reads; choose another output\n";
      return kExitUsage;
    }
  return 0;
}

int check_output_path(const std::string& output,
                      const std::function<void(const std::filesystem::path&)>& check_format) {
  const std::filesystem::path path(output);
  try {
    check_format(path);
  } catch (const InputError& e) {
    std::cerr << e.what() << "\n";
    return kExitUsage;
  }
  const std::filesystem::path folder = path.has_parent_path() ? path.parent_path() : ".";
  std::error_code ec;  // a folder that cannot be looked into reads as missing here; the write says why
  if (!std::filesystem::is_directory(folder, ec)) {
    std::cerr << output << ": error: the output folder '" << folder.string()
              << (std::filesystem::exists(folder, ec) ? "' is not a folder\n" : "' does not exist\n");
    return kExitBadInput;
  }
  // Said before the work, not after it (a render, a bake) when the rename fails.
  if (std::filesystem::is_directory(path, ec)) {
    std::cerr << output << ": error: the output is a folder; name a file in it\n";
    return kExitBadInput;
  }
  // The finished file is renamed over the target: a pipe or a device there
  // would be replaced by a file (a FIFO a reader waits on, a node in /dev).
  if (!replaceable_by_a_file(path)) {
    std::cerr << output << ": error: the output is not a file (a pipe, device or socket); name a file\n";
    return kExitBadInput;
  }
  return kExitOk;
}

namespace {

// strtod's reading of the whole text, or nothing. Hexadecimal ("0x10"),
// which strtod takes, is refused: options are decimal.
std::optional<double> decimal(const std::string& text) {
  if (text.empty() || text.find_first_of("xX") != std::string::npos) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size()) return std::nullopt;
  return v;
}

// The exact value of a decimal text ([+-]digits[.digits][e[+-]digits]) that
// is a whole number; std::nullopt for other texts (a fraction, "inf", hex),
// and +-kHuge for whole numbers of 10^18 or more. strtod alone rounds: past
// 2^53, "9007199254740993" read as 2^53 and passed a check against 2^53.
constexpr long long kHuge = 1'000'000'000'000'000'000LL;
std::optional<long long> exact_whole(std::string_view text) {
  std::size_t k = 0;
  while (k < text.size() && std::isspace(static_cast<unsigned char>(text[k]))) ++k;  // as strtod skips it
  const bool negative = k < text.size() && text[k] == '-';
  if (k < text.size() && (text[k] == '-' || text[k] == '+')) ++k;
  std::string digits;  // the mantissa's digits, without the point
  long long exponent = 0;  // the value is digits * 10^exponent
  bool any = false, point = false;
  for (; k < text.size(); ++k) {
    const char c = text[k];
    if (c == '.' && !point) point = true;
    else if (c >= '0' && c <= '9') {
      any = true;
      if (!digits.empty() || c != '0') digits += c;  // leading zeros say nothing
      if (point) --exponent;
    } else break;
  }
  if (!any) return std::nullopt;
  if (k < text.size() && (text[k] == 'e' || text[k] == 'E')) {
    ++k;
    const bool down = k < text.size() && text[k] == '-';
    if (k < text.size() && (text[k] == '-' || text[k] == '+')) ++k;
    if (k == text.size()) return std::nullopt;
    long long e = 0;
    for (; k < text.size() && text[k] >= '0' && text[k] <= '9'; ++k) e = std::min(e * 10 + (text[k] - '0'), 1'000'000LL);
    exponent += down ? -e : e;
  }
  if (k != text.size()) return std::nullopt;
  while (!digits.empty() && digits.back() == '0') digits.pop_back(), ++exponent;
  if (digits.empty()) return 0;
  if (exponent < 0) return std::nullopt;  // its last digit is a fraction's
  if (static_cast<long long>(digits.size()) + exponent > 18) return negative ? -kHuge : kHuge;
  long long v = 0;  // below 10^18: no overflow
  for (const char c : digits) v = v * 10 + (c - '0');
  for (long long e = 0; e < exponent; ++e) v *= 10;
  return negative ? -v : v;
}

// A validator for an integer option from lo to hi (|lo|, |hi| < 10^18). It
// rewrites the text as plain decimal before CLI11 converts it: CLI11 reads
// "010" as octal (8) and refuses "1e3"; here they are 10 and 1000, and "1.5"
// is no whole number.
CLI::Validator whole_number(long long lo, long long hi, std::string wanted, std::string name) {
  return CLI::Validator(
      [lo, hi, wanted](std::string& text) -> std::string {
        const std::optional<double> v = decimal(text);
        if (!v || std::isnan(*v)) return "'" + text + "' is not a number";
        const std::optional<long long> whole = exact_whole(text);
        const bool in_range = whole ? *whole >= lo && *whole <= hi
                                    : *v >= static_cast<double>(lo) && *v <= static_cast<double>(hi);
        if (!in_range) return "must be " + wanted + ", got " + text;
        if (!whole) return "must be a whole number, got " + text;
        text = std::to_string(*whole);
        return {};
      },
      std::move(name));
}

}  // namespace

const CLI::Validator& positive_whole_number() {
  // 2^53: every count up to it is exact as a double, as the scene's numbers are.
  static const CLI::Validator check =
      whole_number(1, 1LL << 53, fmt::format("from 1 to {} (2^53)", 1LL << 53), "POSITIVE");
  return check;
}

CLI::Validator whole_number_from(int lo, int hi) {
  return whole_number(lo, hi, fmt::format("from {} to {}", lo, hi), fmt::format("{}..{}", lo, hi));
}

CLI::Validator thread_count() { return whole_number_from(1, kMaxThreads); }
CLI::Validator film_side() { return whole_number_from(1, kMaxFilmSide); }
CLI::Validator spp_count() { return whole_number_from(1, kMaxSpp); }

const CLI::Validator& non_negative_number() {
  static const CLI::Validator check = CLI::Validator(
      [](std::string& text) -> std::string {
        const std::optional<double> v = decimal(text);
        if (!v) return "'" + text + "' is not a number";
        if (!(*v >= 0)) return "must be 0 or more, got " + text;
        return {};
      },
      "NONNEGATIVE");
  return check;
}

void print_warnings(const std::vector<std::string>& warnings) {
  for (const std::string& w : warnings) std::cerr << valid_utf8(w) << "\n";
}

int report_errors(const std::function<int()>& body) {
  try {
    return body();
  } catch (const Interrupted& e) {
    std::cerr << "deflect: interrupted; no output written\n";
    return 128 + e.signal();
  } catch (const LocatedError& e) {  // bad input, unwritable outputs: they say where
    std::cerr << valid_utf8(e.what()) << "\n";
  } catch (const std::bad_alloc&) {  // within --max-memory, but more than the machine could give
    std::cerr << "deflect: error: out of memory: the machine could not give what --max-memory allows; lower "
                 "--max-memory (its default is half of the machine's memory) or free memory\n";
  } catch (const std::exception& e) {
    std::cerr << "deflect: error: " << valid_utf8(e.what()) << "\n";
  }
  return kExitBadInput;
}

}  // namespace deflect::cli
