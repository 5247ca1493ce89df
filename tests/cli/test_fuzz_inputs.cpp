// Deterministic mutation fuzzing of the .npy reader and the ReservoirSpec TOML reader (issue 15):
// in process, every mutated input is either accepted or refused with InvalidArgument carrying a
// one-line message (any other exception, a crash or a hang fails the test); through the `rcnav`
// executable, a sample of them must end with exit 0 or 2 (never a signal, never the 60 s
// timeout, never exit 1) and a one-line error. RCNAV_FUZZ_INPUTS (in process) and
// RCNAV_FUZZ_PROCESS_INPUTS (per command) fuzz longer on demand.
#include <catch2/catch.hpp>

#include <cstdio>

#include "cli_support.hpp"
#include "fuzz_mutator.hpp"
#include "rcnav/engine/reservoir_spec.hpp"
#include "rcnav/kernels/error.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_cli_fuzz_inputs {

using namespace cli_test;
using rcnav::MatrixXd;

namespace {

std::vector<std::string> npy_seeds() {
  std::vector<std::string> seeds;
  seeds.push_back(rcnav::npy::encode(rcnav::npy::from_matrix(0.1 * pattern(4, 4, 1.0))));
  rcnav::npy::Array v;
  v.shape = {3};
  v.data = {1, 2, 3};
  seeds.push_back(rcnav::npy::encode(v));
  seeds.push_back(rcnav::npy::encode(v, rcnav::npy::StoredType::Float32));
  rcnav::npy::Array b;
  b.shape = {2, 3, 1};
  b.data = {1, 2, 3, 4, 5, 6};
  seeds.push_back(rcnav::npy::encode(b));
  return seeds;
}

std::vector<std::string> spec_seeds() {
  rcnav::engine::ReservoirSpec s;
  s.size = 30;
  rcnav::engine::ReservoirSpec p = s;
  p.pools = {{0.5, 0, 0.1}, {0.5, 0, 1.0}};
  p.bias = true;
  return {rcnav::engine::to_toml(s), rcnav::engine::to_toml(p), "size = 20\nleak = 0.5\nspectral_radius = 0.9\n"};
}

// Runs `rcnav <args>` under a 60 s timeout; the exit code, or 128 + signal, or 124 on timeout.
Result run_limited(const TempDir& dir, const std::string& args) {
  const std::string out = dir / ".stdout", err = dir / ".stderr";
  const std::string command = "timeout -s KILL 60 " + std::string(RCNAV_EXE) + " " + args + " >" + out + " 2>" + err;
  const int status = std::system(command.c_str());
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.err = read_text(err);
  return r;
}

template <class Parse>
void fuzz_in_process(const std::string& what, const std::vector<std::string>& seeds, std::uint64_t seed, int count,
                     Parse&& parse) {
  fuzz::Mutator m(seed);
  int accepted = 0, refused = 0;
  for (int i = 0; i < count; ++i) {
    const std::string input = m.mutate(seeds[m.below(seeds.size())]);
    try {
      parse(input);
      ++accepted;
    } catch (const rcnav::InvalidArgument& e) {
      ++refused;
      if (!fuzz::one_printable_line(e.what())) FAIL_CHECK(what << " input " << i << ": message not one line: " << e.what());
    } catch (const std::exception& e) {
      FAIL_CHECK(what << " input " << i << ": " << typeid(e).name() << ": " << e.what());
    }
  }
  std::printf("fuzz %s: %d inputs, %d accepted, %d refused\n", what.c_str(), count, accepted, refused);
  CHECK(refused > 0);
}

}  // namespace

TEST_CASE("fuzzed .npy files are accepted or refused with a one-line message", "[cli][fuzz]") {
  fuzz_in_process(".npy", npy_seeds(), 15001, fuzz::input_count(3000),
                  [](const std::string& bytes) { (void)rcnav::npy::decode(bytes, "fuzz.npy"); });
}

TEST_CASE("fuzzed spec TOML is accepted as a valid spec or refused with a one-line message", "[cli][fuzz]") {
  fuzz_in_process("spec TOML", spec_seeds(), 15002, fuzz::input_count(3000), [](const std::string& text) {
    const auto spec = rcnav::engine::parse_spec_toml(text, "fuzz.toml");
    REQUIRE(spec.is_valid());
  });
}

TEST_CASE("rcnav on fuzzed .npy and spec files exits 0 or 2 with one line, never a signal or a hang",
          "[cli][fuzz]") {
  TempDir dir;
  save(dir / "U.npy", pattern(20, 1, 1.0, 2));
  const int count = fuzz::input_count(100, "RCNAV_FUZZ_PROCESS_INPUTS");
  fuzz::Mutator m(15003);
  const auto npys = npy_seeds();
  const auto specs = spec_seeds();
  int exit0 = 0, exit2 = 0;
  for (int i = 0; i < count; ++i) {
    {
      std::ofstream(dir / "f.npy", std::ios::binary) << m.mutate(npys[m.below(npys.size())]);
      const Result r = run_limited(dir, "info --W " + (dir / "f.npy"));
      INFO("npy input " << i << ": exit " << r.code << ": " << r.err);
      CHECK((r.code == 0 || r.code == 2));
      if (r.code == 2) CHECK(line_count(r.err) == 1);
      exit0 += r.code == 0;
      exit2 += r.code == 2;
    }
    {
      std::ofstream(dir / "s.toml", std::ios::binary) << m.mutate(specs[m.below(specs.size())]);
      const Result r = run_limited(dir, "harvest --spec " + (dir / "s.toml") + " --u " + (dir / "U.npy") + " --out " +
                                            (dir / "x.npy"));
      INFO("spec input " << i << ": exit " << r.code << ": " << r.err);
      CHECK((r.code == 0 || r.code == 2));
      if (r.code == 2) CHECK(line_count(r.err) == 1);
      exit0 += r.code == 0;
      exit2 += r.code == 2;
    }
  }
  std::printf("fuzz rcnav: %d runs, %d exit 0, %d exit 2\n", 2 * count, exit0, exit2);
}

}  // namespace rcnav_test_cli_fuzz_inputs
