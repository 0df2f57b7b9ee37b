// The whole-pipeline target: generate on a coarse grid, the input a mesh file's bytes. The mesh is read as a user's
// file would be (by the extension its first bytes call for), then made a solid, given a wire-frame and rated, with
// its analyses: everything `bestpick generate` does but writing the file. The contract is the loaders' (returns,
// or an InputError of one line); scripts/test-fuzz.sh adds the limits of memory (2 GB) and time per input.
//
// It links the release build of the library (scripts/test.sh's build/release), not a copy compiled for coverage: a
// second whole build under clang would cost CI minutes, so the fuzzer mutates the seeds without feedback from the
// library's branches, the way the campaign of bit-flipped meshes that found the failures it guards did.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include "bestpick/core/parallel.hpp"
#include "bestpick/gripper/gripper.hpp"
#include "bestpick/mesh/mesh_io.hpp"
#include "bestpick/quality/generate.hpp"
#include "fuzz_contract.hpp"

namespace {

constexpr char kTarget[] = "generate";

// The extension a user's file with these first bytes would have (LoadMesh goes by the extension).
std::string ExtensionOf(const std::uint8_t* data, std::size_t size) {
  const std::string head(reinterpret_cast<const char*>(data), std::min<std::size_t>(size, 80));
  const auto starts = [&](const char* prefix) { return head.rfind(prefix, 0) == 0; };
  if (starts("ply")) return ".ply";
  if (starts("OFF") || starts("COFF") || starts("NOFF")) return ".off";
  if (starts("<")) return ".dae";
  if (starts("solid") || size < 6) return ".stl";
  for (const char* obj : {"v ", "#", "o ", "g ", "f ", "vn ", "mtllib"})
    if (starts(obj)) return ".obj";
  return ".stl";  // a binary STL has no magic
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  bestpick::fuzz::InitializeContract();
  bestpick::SetNumThreads(1);  // libFuzzer runs two targets at a time on CI's two cores
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace bestpick;
  const std::string path = fuzz::SaveScratchInput(kTarget, ExtensionOf(data, size), data, size);
  fuzz::CheckContract(kTarget, [&] {
    const mesh::TriangleMesh part = mesh::LoadMesh(path);
    quality::GenerateOptions options;
    // Coarse: about ten steps across the part, whatever its size, within the step's limits.
    const double size_m = part.empty() ? 0.0 : part.bounds().sizes().maxCoeff();
    options.step = std::clamp(size_m / 10, 1e-3, 1.0);
    const quality::GraspSet set = quality::GenerateGrasps(part, gripper::Gripper::Default(), options);
    (void)set;
  });
  return 0;
}
