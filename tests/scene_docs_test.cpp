// Keeps docs/scene-format.md honest: every ```json block in it is a complete
// scene and must load without error or warning. Fragments that are not whole
// scenes use another fence tag (```jsonc, ```text).
#include <gtest/gtest.h>

#include <cstddef>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "scene/json/input_error.h"
#include "scene/scene_loader.h"

namespace deflect {
namespace {

const char* const kDocPath = DEFLECT_SOURCE_DIR "/docs/scene-format.md";

struct FencedBlock {
  std::string tag;  // the info string's first word: "json", "jsonc", "" ...
  int first_line = 0;  // 1-based line of the first line inside the fence
  std::string text;
};

struct Extraction {
  std::vector<FencedBlock> blocks;
  int unterminated_at = 0;  // line of an opening fence never closed, 0 if none
};

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

// CommonMark backtick fences: an opening line of three or more backticks
// (indented at most three spaces) and a closing line of at least as many.
Extraction extract_fenced_blocks(const std::string& markdown) {
  Extraction out;
  std::istringstream in(markdown);
  std::string line;
  int number = 0;
  bool inside = false;
  std::size_t fence_length = 0;
  int opened_at = 0;
  FencedBlock current;
  while (std::getline(in, line)) {
    ++number;
    const std::size_t indent = line.find_first_not_of(' ');
    const bool may_fence = indent != std::string::npos && indent <= 3 && line[indent] == '`';
    std::size_t ticks = 0;
    if (may_fence) {
      while (indent + ticks < line.size() && line[indent + ticks] == '`') ++ticks;
    }
    if (!inside) {
      if (ticks >= 3) {
        const std::string info = trim(line.substr(indent + ticks));
        inside = true;
        fence_length = ticks;
        opened_at = number;
        current = FencedBlock{info.substr(0, info.find_first_of(" \t")), number + 1, {}};
      }
      continue;
    }
    if (ticks >= fence_length && trim(line.substr(indent + ticks)).empty()) {
      inside = false;
      out.blocks.push_back(current);
      continue;
    }
    current.text += line;
    current.text += '\n';
  }
  if (inside) out.unterminated_at = opened_at;
  return out;
}

std::string read_doc() {
  std::ifstream in(kDocPath, std::ios::binary);
  if (!in) return {};
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(SceneDocs, ExtractsFencedBlocks) {
  const Extraction e = extract_fenced_blocks(
      "intro ```json inline``` text\n"
      "```json\n"
      "{}\n"
      "```\n"
      "````jsonc extra\n"
      "```\n"
      "````\n"
      "```\n"
      "plain\n"
      "```\n");
  ASSERT_EQ(e.blocks.size(), 3u);
  EXPECT_EQ(e.blocks[0].tag, "json");
  EXPECT_EQ(e.blocks[0].first_line, 3);
  EXPECT_EQ(e.blocks[0].text, "{}\n");
  EXPECT_EQ(e.blocks[1].tag, "jsonc");
  EXPECT_EQ(e.blocks[1].text, "```\n");
  EXPECT_EQ(e.blocks[2].tag, "");
  EXPECT_EQ(e.unterminated_at, 0);
  EXPECT_EQ(extract_fenced_blocks("```json\n{}\n").unterminated_at, 1);
}

TEST(SceneDocs, EveryJsonBlockIsAValidScene) {
  const std::string doc = read_doc();
  ASSERT_FALSE(doc.empty()) << "cannot read " << kDocPath;
  const Extraction e = extract_fenced_blocks(doc);
  ASSERT_EQ(e.unterminated_at, 0) << kDocPath << ":" << e.unterminated_at << ": fence never closed";

  int checked = 0;
  for (const FencedBlock& block : e.blocks) {
    if (block.tag != "json") continue;
    ++checked;
    // Blank lines in front make the loader's line numbers those of the .md file.
    const std::string text = std::string(static_cast<std::size_t>(block.first_line - 1), '\n') + block.text;
    try {
      const LoadedScene loaded = load_scene_text(text, "docs/scene-format.md", DEFLECT_SOURCE_DIR, {});
      for (const std::string& w : loaded.warnings) ADD_FAILURE() << w;
    } catch (const InputError& error) {
      ADD_FAILURE() << "the ```json block at docs/scene-format.md:" << block.first_line
                    << " is not a valid scene (tag fragments ```jsonc):\n"
                    << error.what();
    }
  }
  // Guards against the extraction silently finding nothing.
  EXPECT_GE(checked, 10) << "expected the reference's example scenes";
}

}  // namespace
}  // namespace deflect
