// ImageWriter on threads of its own writes the same files as in the caller's thread (the
// PNGs byte for byte; the EXRs, whose header holds the time they were written, pixel for
// pixel); a write that fails is an InputError naming the path.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>

#include "core/errors.hpp"
#include "core/scene.hpp"
#include "gl/selection.hpp"
#include "judge/check.hpp"
#include "report/image_module.hpp"
#include "report/images.hpp"

namespace glp {
namespace {

namespace fs = std::filesystem;

std::map<std::string, std::string> filesUnder(const fs::path& dir) {
  std::map<std::string, std::string> r;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) {
      std::ifstream f(e.path(), std::ios::binary);
      r[fs::relative(e.path(), dir).string()] =
          std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    }
  return r;
}

struct Dir {
  fs::path path = fs::temp_directory_path() / ("glparity-image-threads-" + std::to_string(::getpid()));
  Dir() { fs::remove_all(path); }
  ~Dir() { fs::remove_all(path); }
};

void writeAll(const std::string& dir, ImageSet set, unsigned threads) {
  auto sel = selectBackends("reference-float");
  std::vector<Backend*> bs{sel.backends[0].get()};
  ImageWriter writer(dir, set, threads);
  CheckOptions opt;
  opt.observer = &writer;
  checkScenes(loadSceneFile(std::string(GLP_SOURCE_DIR) + "/tests/scenes/variants.json"), bs, opt);
  writer.finish();
}

TEST(ImageWriterThreads, WritesTheSameFilesAsInTheCallersThread) {
  Dir d;
  for (const bool exr : {false, true}) {
    ImageSet set;
    set.exr = exr;
    const fs::path inline_dir = d.path / (exr ? "exr-inline" : "png-inline"), pool_dir = d.path / (exr ? "exr-pool" : "png-pool");
    writeAll(inline_dir.string(), set, 0);
    writeAll(pool_dir.string(), set, 3);
    const auto a = filesUnder(inline_dir), b = filesUnder(pool_dir);
    EXPECT_GT(a.size(), 4u);
    EXPECT_EQ(a.size(), b.size());
    for (const auto& [name, bytes] : a) {
      ASSERT_TRUE(b.count(name)) << name;
      EXPECT_EQ(name.find(".tmp"), std::string::npos) << name;
      const bool is_exr = name.size() > 4 && name.substr(name.size() - 4) == ".exr";
      if (!exr) EXPECT_FALSE(is_exr) << name;
      if (!is_exr) {
        EXPECT_TRUE(b.at(name) == bytes) << name << " differs";
        continue;
      }
      const imageio::ImageData x = imageio::readImage((inline_dir / name).string());
      const imageio::ImageData y = imageio::readImage((pool_dir / name).string());
      EXPECT_EQ(x.width, y.width);
      EXPECT_EQ(x.names, y.names) << name;
      EXPECT_TRUE(x.pixels == y.pixels) << name << ": the pixels differ";
      EXPECT_EQ(x.description, y.description) << name;
    }
  }
}

// (The reference's images come first, in the caller's thread: a folder that cannot be made
// fails there; an evaluator's failed write comes out of finish() the same way.)
TEST(ImageWriterThreads, AWriteThatFailsIsAnInputErrorNamingThePath) {
  Dir d;
  fs::create_directories(d.path);
  const fs::path file = d.path / "a-file";
  std::ofstream(file) << "x";
  try {
    writeAll((file / "images").string(), ImageSet{}, 2);
    ADD_FAILURE() << "writing under a file succeeded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace glp
