// Test main: seeds the C RNG so any test that uses rand() is reproducible, and points the disk
// cache (lchf/pose_search_cache.h) at a folder of this process, so tests neither write into the
// user's home nor read what another build left there.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

int main(int argc, char** argv) {
  std::srand(12345);
  const std::filesystem::path cache =
      std::filesystem::temp_directory_path() / ("lchf_test_cache_" + std::to_string(::getpid()));
  ::setenv("LCHF_CACHE_DIR", cache.c_str(), 1);
  ::testing::InitGoogleTest(&argc, argv);
  const int result = RUN_ALL_TESTS();
  std::error_code ignored;
  std::filesystem::remove_all(cache, ignored);
  return result;
}
