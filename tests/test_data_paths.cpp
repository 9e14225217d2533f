// Where a program of the build tree finds its data (vsgrasp/base/data_paths.hpp): the
// source tree's models and data files through <build>/vsgrasp-data-paths.txt, the models
// the build makes in the build tree, and $VSGRASP_MODELS in front of both. The installed
// layout (<prefix>/share/vsgrasp) is test_installed_package's.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "support/test_support.hpp"
#include "vsgrasp/base/data_paths.hpp"

using namespace vsgrasp;
namespace fs = std::filesystem;

namespace {

fs::path build_dir() { return fs::path(test::binary_path("x")).parent_path().parent_path(); }

bool same(const fs::path& a, const fs::path& b) { return fs::weakly_canonical(a) == fs::weakly_canonical(b); }

// $VSGRASP_MODELS for the life of one test.
class ModelsVariable {
 public:
  explicit ModelsVariable(const char* value) {
    if (const char* v = std::getenv("VSGRASP_MODELS")) saved_ = v, had_ = true;
    if (value)
      ::setenv("VSGRASP_MODELS", value, 1);
    else
      ::unsetenv("VSGRASP_MODELS");
  }
  ~ModelsVariable() {
    if (had_)
      ::setenv("VSGRASP_MODELS", saved_.c_str(), 1);
    else
      ::unsetenv("VSGRASP_MODELS");
  }

 private:
  std::string saved_;
  bool had_ = false;
};

}  // namespace

TEST(DataPaths, ExecutableDirIsTheTestsFolder) { EXPECT_TRUE(same(executable_dir(), build_dir() / "tests")); }

TEST(DataPaths, BuildTreeFindsTheSourceModels) {
  ModelsVariable unset(nullptr);
  EXPECT_TRUE(same(models_dir(), test::source_path("models"))) << models_dir();
  EXPECT_TRUE(fs::is_regular_file(fs::path(models_dir()) / "pepper.urdf"));
}

TEST(DataPaths, BuildTreeFindsTheDataFilesOfTheSourceTree) {
  EXPECT_TRUE(same(data_file("servo.yaml"), test::source_path("processes/servo/servo.yaml"))) << data_file("servo.yaml");
  EXPECT_TRUE(same(data_file("procman.cfg"), test::source_path("procman.cfg"))) << data_file("procman.cfg");
}

TEST(DataPaths, UnknownDataFileNamesTheInstalledPlace) {
  // Nothing found: the place an installed program would look, for the error to name.
  EXPECT_TRUE(same(data_file("no-such-file.yaml"), build_dir() / "share/vsgrasp/no-such-file.yaml"))
      << data_file("no-such-file.yaml");
}

TEST(DataPaths, GeneratedModelsComeFromTheBuildTree) {
  ModelsVariable unset(nullptr);
  // The source models hold no keypoints (made by the build, out of git): the build tree's.
  ASSERT_FALSE(fs::exists(test::source_path("models/box_keypoints.bin")));
  EXPECT_TRUE(same(generated_model_file("box_keypoints.bin"), build_dir() / "models/box_keypoints.bin"))
      << generated_model_file("box_keypoints.bin");
}

TEST(DataPaths, VariableNamesTheModelsFolder) {
  const fs::path dir = fs::temp_directory_path() / ("vsgrasp-data-paths-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  {
    ModelsVariable set(dir.c_str());
    EXPECT_EQ(models_dir(), dir.string());
    // A generated model it does not hold still comes from the build tree; one it holds from it.
    EXPECT_TRUE(same(generated_model_file("box_keypoints.bin"), build_dir() / "models/box_keypoints.bin"));
    std::ofstream(dir / "box_keypoints.bin") << "x";
    EXPECT_EQ(generated_model_file("box_keypoints.bin"), (dir / "box_keypoints.bin").string());
  }
  {
    ModelsVariable empty("");  // set but empty: as if unset
    EXPECT_TRUE(same(models_dir(), test::source_path("models")));
  }
  fs::remove_all(dir);
}
