// Uses the installed libperceptive the way a downstream controller would; exits non-zero on any mismatch.
#include <perceptive/common/errors.hpp>
#include <perceptive/common/legs.hpp>

#include <cstdio>
#include <string>

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  const std::string repo = argv[1];
  (void)repo;
  if (perceptive::kNumJoints != 12) return 1;
  // An exception type defined in the shared library is caught by type here.
  try {
    throw perceptive::ModelError("consumer: test");
  } catch (const perceptive::ModelError& e) {
    if (std::string(e.what()) != "consumer: test") return 1;
  }
  std::printf("consumer: linked libperceptive\n");
  return 0;
}
