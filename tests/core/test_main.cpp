// Test main: seeds the C RNG so any test that uses rand() is reproducible.
#include <gtest/gtest.h>

#include <cstdlib>

int main(int argc, char** argv) {
  std::srand(12345);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
