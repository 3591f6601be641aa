// Writes tests/core's TinyModel as a model file: the small seed of the model fuzz target.
// Usage: fuzz_make_model_seed OUT.lcm
#include <cstdio>

#include "lipcart/model_io.h"
#include "test_models.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUT.lcm\n", argv[0]);
    return 2;
  }
  const lipcart::Status st = lipcart::WriteModelFile(lipcart::testing::TinyModel(), argv[1]);
  if (!st.ok()) std::fprintf(stderr, "%s\n", st.ToString().c_str());
  return st.ok() ? 0 : 1;
}
