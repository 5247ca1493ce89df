// Bad input to every subcommand: exit code 2 (3 for numerical failures), one line on stderr
// "rcnav <cmd>: error: <argument> ...", and no output file (nor temporary) left behind.
#include <catch2/catch.hpp>

#include <algorithm>
#include <fstream>
#include <limits>

#include "cli_support.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_cli_errors {

using namespace cli_test;
using rcnav::MatrixXd;

namespace {

// Runs a command that must fail and checks the error contract.
void expect_error(const TempDir& dir, const std::string& args, const std::string& cmd, const std::string& argument,
                  const std::string& reason = "", int code = 2) {
  auto before = dir.files();
  const Result r = run_rcnav(dir, args);
  auto after = dir.files();
  std::sort(before.begin(), before.end());
  std::sort(after.begin(), after.end());
  INFO("rcnav " << args << "\nstderr: " << r.err);
  CHECK(r.code == code);
  CHECK(line_count(r.err) == 1);
  CHECK(r.err.rfind("rcnav" + (cmd.empty() ? "" : " " + cmd) + ": error: ", 0) == 0);
  CHECK(contains(r.err, argument));
  if (!reason.empty()) CHECK(contains(r.err, reason));
  CHECK(after == before);  // nothing written, not even a temporary file
}

struct Files {
  TempDir dir;
  Files() {
    save(dir / "W.npy", pattern(4, 4, 0.3, 1));
    save(dir / "Win.npy", pattern(4, 2, 1.0, 2));
    save(dir / "U.npy", pattern(10, 2, 1.0, 3));
    save(dir / "Y.npy", pattern(10, 1, 1.0, 4));
    save(dir / "X.npy", pattern(10, 3, 1.0, 5));
  }
  std::string operator/(const std::string& n) const { return dir / n; }
  std::string harvest(const std::string& extra) const {
    return "harvest --W " + (dir / "W.npy") + " --Win " + (dir / "Win.npy") + " --u " + (dir / "U.npy") + " --out " +
           (dir / "out.npy") + " " + extra;
  }
};

}  // namespace

TEST_CASE("command-line parse errors exit with 2 and one line", "[cli][errors]") {
  Files f;
  expect_error(f.dir, "", "", "subcommand");
  expect_error(f.dir, "frobnicate", "", "frobnicate");
  expect_error(f.dir, f.harvest("--no-such-flag"), "harvest", "--no-such-flag");
  expect_error(f.dir, "harvest --W " + (f / "W.npy") + " --u " + (f / "U.npy"), "harvest", "--out");
  expect_error(f.dir, "train --states " + (f / "X.npy") + " --targets " + (f / "Y.npy") + " --out " + (f / "o.npy"), "train",
               "--ridge");
  expect_error(f.dir, "resample --in " + (f / "X.npy") + " --up two --down 1 --out " + (f / "o.npy"), "resample", "--up");
  expect_error(f.dir, "--threads -1 info --W " + (f / "W.npy"), "info", "--threads");
}

TEST_CASE("harvest rejects bad arguments", "[cli][errors][harvest]") {
  Files f;
  SECTION("leak outside (0, 1]") {
    for (const char* leak : {"0", "1.5", "-0.2", "nan", "inf", "fast"}) expect_error(f.dir, f.harvest(std::string("--leak ") + leak), "harvest", "--leak");
    save(f / "leak_bad.npy", rcnav::npy::Array{{4}, {0.5, 0.5, 1.2, 0.5}});
    expect_error(f.dir, f.harvest("--leak " + (f / "leak_bad.npy")), "harvest", "--leak", "index 2");
    save(f / "leak_len.npy", rcnav::npy::Array{{3}, {0.5, 0.5, 0.5}});
    expect_error(f.dir, f.harvest("--leak " + (f / "leak_len.npy")), "harvest", "--leak", "(3,)");
    expect_error(f.dir, f.harvest("--leak-form under"), "harvest", "--leak-form");
  }
  SECTION("wrong shapes name the argument and the shapes") {
    save(f / "W34.npy", pattern(3, 4, 0.3, 6));
    expect_error(f.dir, "harvest --W " + (f / "W34.npy") + " --Win " + (f / "Win.npy") + " --u " + (f / "U.npy") + " --out " + (f / "o.npy"),
                 "harvest", "--W", "(3, 4)");
    save(f / "Win5.npy", pattern(5, 2, 1.0, 7));
    expect_error(f.dir, "harvest --W " + (f / "W.npy") + " --Win " + (f / "Win5.npy") + " --u " + (f / "U.npy") + " --out " + (f / "o.npy"),
                 "harvest", "--Win", "(5, 2)");
    save(f / "U3.npy", pattern(10, 3, 1.0, 8));
    expect_error(f.dir, "harvest --W " + (f / "W.npy") + " --Win " + (f / "Win.npy") + " --u " + (f / "U3.npy") + " --out " + (f / "o.npy"),
                 "harvest", "--Win", "(4, 2)");
    save(f / "b3.npy", rcnav::npy::Array{{3}, {0.1, 0.2, 0.3}});
    expect_error(f.dir, f.harvest("--bias " + (f / "b3.npy")), "harvest", "--bias", "(3,)");
    save(f / "Wfb.npy", pattern(4, 1, 1.0, 9));
    save(f / "Y7.npy", pattern(7, 1, 1.0, 9));
    expect_error(f.dir, f.harvest("--Wfb " + (f / "Wfb.npy") + " --teacher " + (f / "Y7.npy")), "harvest", "--teacher", "7 rows");
    expect_error(f.dir, f.harvest("--Wfb " + (f / "Wfb.npy")), "harvest", "--Wfb", "--teacher");
    rcnav::npy::Array four{{1, 1, 1, 1}, {1.0}};
    save(f / "U4d.npy", four);
    expect_error(f.dir, "harvest --W " + (f / "W.npy") + " --Win " + (f / "Win.npy") + " --u " + (f / "U4d.npy") + " --out " + (f / "o.npy"),
                 "harvest", "--u", "(1, 1, 1, 1)");
  }
  SECTION("NaN or Inf in inputs") {
    MatrixXd U = pattern(10, 2, 1.0, 3);
    U(4, 1) = std::numeric_limits<double>::quiet_NaN();
    save(f / "Unan.npy", U);
    expect_error(f.dir, "harvest --W " + (f / "W.npy") + " --Win " + (f / "Win.npy") + " --u " + (f / "Unan.npy") + " --out " + (f / "o.npy"),
                 "harvest", "--u", "[4, 1]");
    MatrixXd W = pattern(4, 4, 0.3, 1);
    W(0, 0) = std::numeric_limits<double>::infinity();
    save(f / "Winf.npy", W);
    expect_error(f.dir, "harvest --W " + (f / "Winf.npy") + " --Win " + (f / "Win.npy") + " --u " + (f / "U.npy") + " --out " + (f / "o.npy"),
                 "harvest", "--W", "inf");
  }
  SECTION("missing, malformed and truncated files") {
    expect_error(f.dir, "harvest --W " + (f / "nope.npy") + " --Win " + (f / "Win.npy") + " --u " + (f / "U.npy") + " --out " + (f / "o.npy"),
                 "harvest", "--W", "no such file");
    {
      std::ofstream bad(f / "text.npy");
      bad << "1,2,3\n";
    }
    expect_error(f.dir, "harvest --W " + (f / "W.npy") + " --Win " + (f / "Win.npy") + " --u " + (f / "text.npy") + " --out " + (f / "o.npy"),
                 "harvest", "--u", "magic");
    const std::string full = read_text(f / "U.npy");
    {
      std::ofstream cut(f / "cut.npy", std::ios::binary);
      cut << full.substr(0, full.size() - 5);
    }
    expect_error(f.dir, "harvest --W " + (f / "W.npy") + " --Win " + (f / "Win.npy") + " --u " + (f / "cut.npy") + " --out " + (f / "o.npy"),
                 "harvest", "--u " + (f / "cut.npy"), "truncated");
    expect_error(f.dir, "harvest --W " + (f / "W.npy") + " --Win " + (f / "Win.npy") + " --u " + (f / "U.npy") + " --out " +
                            (f / "no_dir/o.npy"), "harvest", "--out", "does not exist");
  }
  SECTION("other values") {
    expect_error(f.dir, f.harvest("--noise -0.1"), "harvest", "--noise");
    expect_error(f.dir, "harvest --Win " + (f / "Win.npy") + " --u " + (f / "U.npy") + " --out " + (f / "o.npy"), "harvest", "--W");
    expect_error(f.dir, "harvest --W " + (f / "W.npy") + " --u " + (f / "U.npy") + " --out " + (f / "o.npy"), "harvest", "--u",
                 "--Win");
  }
  SECTION("a failed run leaves an existing output file untouched") {
    save(f / "keep.npy", MatrixXd::Constant(2, 2, 7.0));
    const Result r = run_rcnav(f.dir, "harvest --W " + (f / "W.npy") + " --Win " + (f / "Win.npy") + " --u " + (f / "U.npy") +
                                      " --leak 2 --out " + (f / "keep.npy"));
    CHECK(r.code == 2);
    CHECK(load(f / "keep.npy") == MatrixXd::Constant(2, 2, 7.0));
  }
}

TEST_CASE("train rejects bad arguments", "[cli][errors][train]") {
  Files f;
  const std::string base = "train --states " + (f / "X.npy") + " --targets " + (f / "Y.npy") + " --out " + (f / "o.npy");
  expect_error(f.dir, base + " --ridge -1", "train", "--ridge -1", ">= 0");
  expect_error(f.dir, base + " --ridge nan", "train", "--ridge");
  expect_error(f.dir, base + " --ridge 1 --fisher", "train", "--fisher", "--classify");
  save(f / "Y9.npy", pattern(9, 1, 1.0, 4));
  expect_error(f.dir, "train --states " + (f / "X.npy") + " --targets " + (f / "Y9.npy") + " --ridge 1 --out " + (f / "o.npy"),
               "train", "--targets", "9 rows");
  save(f / "L.npy", MatrixXd::Constant(10, 1, 0.5));
  expect_error(f.dir, "train --states " + (f / "X.npy") + " --targets " + (f / "L.npy") + " --ridge 1 --classify --out " + (f / "o.npy"),
               "train", "--targets", "not an integer");
  // lambda = 0 with two equal columns: X'X is singular. A numerical failure: exit code 3.
  MatrixXd X = pattern(10, 3, 1.0, 5);
  X.col(2) = X.col(1);
  save(f / "Xs.npy", X);
  expect_error(f.dir, "train --states " + (f / "Xs.npy") + " --targets " + (f / "Y.npy") + " --ridge 0 --out " + (f / "o.npy"),
               "train", "--ridge 0", "use --ridge > 0", 3);
  // Fisher relabelling of a class without positives is impossible.
  save(f / "L0.npy", MatrixXd::Zero(10, 1));
  expect_error(f.dir, "train --states " + (f / "X.npy") + " --targets " + (f / "L0.npy") +
                          " --ridge 1 --classify --classes 2 --fisher --out " + (f / "o.npy"), "train", "--fisher");
}

TEST_CASE("predict, resample and info reject bad arguments", "[cli][errors]") {
  Files f;
  save(f / "W5.npy", pattern(5, 1, 1.0, 1));
  expect_error(f.dir, "predict --states " + (f / "X.npy") + " --readout " + (f / "W5.npy") + " --out " + (f / "o.npy"), "predict",
               "--readout", "(5, 1)");
  save(f / "W3.npy", pattern(3, 1, 1.0, 1));
  expect_error(f.dir, "predict --states " + (f / "X.npy") + " --readout " + (f / "W3.npy") + " --threshold 0.5 --out " + (f / "o.npy"),
               "predict", "--threshold", "--classify");
  expect_error(f.dir, "predict --states " + (f / "missing.npy") + " --readout " + (f / "W3.npy") + " --out " + (f / "o.npy"),
               "predict", "--states", "no such file");

  expect_error(f.dir, "resample --in " + (f / "X.npy") + " --up 0 --down 1 --out " + (f / "o.npy"), "resample", "--up 0");
  expect_error(f.dir, "resample --in " + (f / "X.npy") + " --up 1 --down -2 --out " + (f / "o.npy"), "resample", "--down");
  expect_error(f.dir, "resample --up 1 --down 2 --out " + (f / "o.npy"), "resample", "--in");

  expect_error(f.dir, "info --W " + (f / "X.npy"), "info", "--W", "square");
  expect_error(f.dir, "info --W " + (f / "none.npy"), "info", "--W", "no such file");
}

TEST_CASE("help and version exit with 0", "[cli]") {
  TempDir dir;
  Result r = run_rcnav(dir, "--version");
  CHECK(r.code == 0);
  CHECK(r.out.rfind("rcnav ", 0) == 0);
  r = run_rcnav(dir, "--help");
  CHECK(r.code == 0);
  for (const char* cmd : {"harvest", "train", "predict", "resample", "info", "demo"}) {
    CHECK(contains(r.out, cmd));
    const Result h = run_rcnav(dir, std::string(cmd) + " --help");
    INFO(cmd);
    CHECK(h.code == 0);
    CHECK(contains(h.out, "--"));
    CHECK(h.err.empty());
  }
  CHECK(contains(run_rcnav(dir, "harvest --help").out, "--leak-form"));
}

}  // namespace rcnav_test_cli_errors
