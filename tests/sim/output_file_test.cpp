// sim/output_file.hpp: outputs are created new and never written through a link planted at
// their temporary name or their final name (issue 20, point 1).
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "sim/output_file.hpp"

using namespace mite::sim;
namespace fs = std::filesystem;

namespace {

std::string fresh_dir(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("output_file_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

std::string text_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Victim {
  std::string path;
  explicit Victim(const std::string& dir) : path(dir + "/victim.txt") { std::ofstream(path) << "someone else's"; }
  bool untouched() const { return text_of(path) == "someone else's"; }
};

}  // namespace

TEST(OutputFile, TheTemporaryNameIsHiddenBesideTheFileWithThisProcesssPid) {
  EXPECT_EQ(temp_name_for("/a/b/report.json"), "/a/b/.report.json.tmp" + std::to_string(::getpid()));
}

TEST(OutputFile, WriteFileAtomicIgnoresALinkPlantedAtItsTemporaryName) {
  const std::string dir = fresh_dir("temp_link");
  const Victim victim(dir);
  const std::string path = dir + "/report.json";
  fs::create_symlink(victim.path, temp_name_for(path));
  write_file_atomic(path, "mite's");
  EXPECT_TRUE(victim.untouched());
  EXPECT_EQ(text_of(path), "mite's");
  EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(path)));
  EXPECT_FALSE(fs::exists(fs::symlink_status(temp_name_for(path))));
}

TEST(OutputFile, WriteFileAtomicReplacesALinkAtTheFinalNameInsteadOfFollowingIt) {
  const std::string dir = fresh_dir("final_link");
  const Victim victim(dir);
  const std::string path = dir + "/summary.csv";
  fs::create_symlink(victim.path, path);
  write_file_atomic(path, "mite's");
  EXPECT_TRUE(victim.untouched());
  EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(path)));
  EXPECT_EQ(text_of(path), "mite's");
}

TEST(OutputFile, CreatingRefusesALinkOrAFileAlreadyThere) {
  const std::string dir = fresh_dir("create");
  const Victim victim(dir);
  fs::create_symlink(victim.path, dir + "/link.csv");
  EXPECT_THROW(OutputFile(dir + "/link.csv", 16), std::runtime_error);
  EXPECT_THROW(create_new_file(victim.path), std::runtime_error);
  // A dangling link too: O_CREAT alone would create its target.
  fs::create_symlink(dir + "/nowhere.txt", dir + "/dangling.csv");
  EXPECT_THROW(create_new_file(dir + "/dangling.csv"), std::runtime_error);
  EXPECT_FALSE(fs::exists(dir + "/nowhere.txt"));
  EXPECT_TRUE(victim.untouched());
  try {
    create_new_file(victim.path);
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(victim.path), std::string::npos) << e.what();
  }
}

TEST(OutputFile, WritesInPiecesAndKeepsOnlyWhatWasFlushed) {
  const std::string dir = fresh_dir("pieces");
  const std::string path = dir + "/energy.csv";
  {
    OutputFile file(path, 10);
    file.write("header\n");  // under the buffer: not yet in the file
    EXPECT_EQ(text_of(path), "");
    file.write("row 1\n");  // over it: flushed
    EXPECT_EQ(text_of(path), "header\nrow 1\n");
    file.write("row 2\n");
    file.flush();
    file.write("dropped\n");  // never flushed: a run that did not finish keeps nothing more
  }
  EXPECT_EQ(text_of(path), "header\nrow 1\nrow 2\n");
}
