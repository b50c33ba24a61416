// The bad-input catalogue (tests/bad-input/cases.txt, files in tests/bad-input/cases/, written by
// tests/bad-input/make_cases.py) run through the command-line program as a user runs it: each case must
// exit with its code (1) and print exactly one line that names the file at fault and contains the case's message;
// no output file may appear, and an output file that was there before must be byte-for-byte unchanged.
// Then every file of Debian's assimp-testmodels invalid/ folder and of the team's 06_nasty folder: none may
// crash (exit code 0 or 1 only, never a signal), whatever Assimp does with it.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace fs = std::filesystem;

namespace {

const fs::path kCases = fs::path(PHONG_SOURCE_DIR) / "tests" / "bad-input";

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

struct CliResult {
  int exitCode;  // -1 when killed by a signal (or the shell reports 128 + signal)
  std::string err;
};

class BadInput : public testing::Test {
 protected:
  fs::path dir;
  void SetUp() override {
    dir = fs::temp_directory_path() / ("phong-bad-input-" + std::to_string(::getpid()) + "-" +
                                       testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }

  CliResult render(const fs::path& input, const fs::path& output) {
    const fs::path errFile = dir / "stderr.txt";
    const std::string cmd = std::string("'") + PHONG_CLI + "' render '" + input.string() + "' -o '" +
                            output.string() + "' --width 32 --height 24 >/dev/null 2>'" + errFile.string() + "'";
    const int status = std::system(cmd.c_str());
    CliResult r{WIFEXITED(status) && WEXITSTATUS(status) < 128 ? WEXITSTATUS(status) : -1, slurp(errFile)};
    fs::remove(errFile);
    return r;
  }

  // Exit 0 (rendered, maybe with a warning) or 1 (one line of error); never a signal, whatever the
  // importer does with the file.
  void expectNoCrash(const fs::path& folder) {
    std::size_t files = 0;
    for (const auto& e : fs::recursive_directory_iterator(folder)) {
      if (!e.is_regular_file()) continue;
      ++files;
      SCOPED_TRACE(e.path().string());
      const CliResult r = render(e.path(), dir / "out.png");
      EXPECT_TRUE(r.exitCode == 0 || r.exitCode == 1) << "exit " << r.exitCode << ": " << r.err;
      if (r.exitCode == 1) {
        EXPECT_NE(r.err.find("error: "), std::string::npos) << r.err;
        EXPECT_FALSE(fs::exists(dir / "out.png"));
      }
      fs::remove(dir / "out.png");
    }
    EXPECT_GT(files, 0u);
  }

  std::vector<std::string> filesInDir() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }
};

struct Case {
  std::string file;
  int exitCode;
  std::string message;
};

std::vector<Case> catalogue() {
  std::vector<Case> cases;
  std::istringstream in(slurp(kCases / "cases.txt"));
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto t1 = line.find('\t'), t2 = line.find('\t', t1 + 1);
    cases.push_back({line.substr(0, t1), std::stoi(line.substr(t1 + 1, t2 - t1 - 1)), line.substr(t2 + 1)});
  }
  return cases;
}

}  // namespace

TEST_F(BadInput, CatalogueHasAtLeast50Cases) { EXPECT_GE(catalogue().size(), 50u); }

// Every case: its exit code, one line naming the file with the expected words, and no output file.
TEST_F(BadInput, EachCaseFailsCleanlyWithoutOutput) {
  for (const Case& c : catalogue()) {
    SCOPED_TRACE(c.file);
    const fs::path input = kCases / "cases" / c.file;
    ASSERT_TRUE(fs::exists(input));
    const CliResult r = render(input, dir / "out.png");
    EXPECT_EQ(r.exitCode, c.exitCode) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    // The file at fault is named: the case itself, or the mesh or MTL file it refers to (whose name the
    // case's message then contains).
    EXPECT_EQ(r.err.rfind("phong: error: " + (kCases / "cases").string() + "/", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << "expected '" << c.message << "' in: " << r.err;
    EXPECT_TRUE(filesInDir().empty()) << "an output or temporary file was left behind";
  }
}

// The same cases with an output file already there: it must survive each failure byte for byte.
TEST_F(BadInput, ExistingOutputUnchanged) {
  const fs::path out = dir / "keep.png";
  const std::string precious = "an earlier render, which a failed one must not destroy";
  std::ofstream(out, std::ios::binary) << precious;
  for (const Case& c : catalogue()) {
    SCOPED_TRACE(c.file);
    const CliResult r = render(kCases / "cases" / c.file, out);
    EXPECT_EQ(r.exitCode, c.exitCode) << r.err;
    EXPECT_EQ(slurp(out), precious);
    EXPECT_EQ(filesInDir(), std::vector<std::string>{"keep.png"});
  }
}

TEST_F(BadInput, AssimpInvalidModelsNeverCrash) {
  const fs::path invalid = fs::path(PHONG_ASSIMP_MODELS) / "invalid";
  if (!fs::exists(invalid)) GTEST_SKIP() << "assimp-testmodels not installed";
  expectNoCrash(invalid);
}

TEST_F(BadInput, SharedNastyFilesNeverCrash) {
  const fs::path nasty = fs::path(PHONG_SHARED_DATA) / "meshes" / "06_nasty";
  if (!fs::exists(nasty)) GTEST_SKIP() << "../shared/data not present";
  expectNoCrash(nasty);
}
