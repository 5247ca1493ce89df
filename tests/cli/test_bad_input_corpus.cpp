// The bad-input corpus of issue 15 as a test: every line of bad_input_corpus.txt is a command,
// the exit code it must give and a fragment its one-line message must contain. Each case runs
// in a fresh folder holding the fixture files; a failing command must leave that folder exactly
// as it was (no partial or stray output, a pre-existing output file unchanged).
#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <unistd.h>

#include <catch2/catch.hpp>

#include <cstdio>
#include <map>

#include "cli_support.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_cli_bad_input_corpus {

using namespace cli_test;
using rcnav::MatrixXd;

namespace {

struct Case {
  int line = 0;
  int exit_code = 0;
  std::string fragment, args;
  bool keep = false;  // the command may leave output (a sweep recording a failed point)
};

struct Corpus {
  std::vector<Case> cases;
  std::map<std::string, std::string> files;  // name -> contents (escapes decoded)
};

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(' '), b = s.find_last_not_of(' ');
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

// "\n", "\t", "\\" and "\xNN" in fixture text, so binary .npy headers can be written as text.
std::string unescape(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '\\' || i + 1 == s.size()) {
      out += s[i];
      continue;
    }
    const char c = s[++i];
    if (c == 'n') out += '\n';
    else if (c == 't') out += '\t';
    else if (c == '\\') out += '\\';
    else if (c == 'x' && i + 2 < s.size() + 1) {
      out += static_cast<char>(std::stoi(s.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else out += c;
  }
  return out;
}

// Format: "EXIT | FRAGMENT | ARGS" (EXIT may carry "+keep"); "file NAME" ... "end" blocks
// define fixture files (lines joined with '\n', escapes decoded); '#' starts a comment line.
Corpus read_corpus(const fs::path& path) {
  Corpus c;
  std::ifstream in(path);
  REQUIRE(in.good());
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line[0] == '#') continue;
    if (line.rfind("file ", 0) == 0) {
      const std::string name = trim(line.substr(5));
      std::string text, body;
      bool first = true;
      while (std::getline(in, body)) {
        ++number;
        if (body == "end") break;
        text += (first ? "" : "\n") + body;
        first = false;
      }
      c.files[name] = unescape(text);
      continue;
    }
    const auto a = line.find(" | "), b = line.find(" | ", a + 3);
    REQUIRE(a != std::string::npos);
    REQUIRE(b != std::string::npos);
    Case k;
    k.line = number;
    std::string code = trim(line.substr(0, a));
    if (const auto plus = code.find("+keep"); plus != std::string::npos) {
      k.keep = true;
      code = code.substr(0, plus);
    }
    k.exit_code = std::stoi(code);
    k.fragment = trim(line.substr(a + 3, b - a - 3));
    k.args = trim(line.substr(b + 3));
    c.cases.push_back(k);
  }
  return c;
}

// Every file under `root` with its contents (the folder's state, to compare before and after).
std::map<std::string, std::string> snapshot(const fs::path& root) {
  std::map<std::string, std::string> s;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    const auto rel = fs::relative(e.path(), root).string();
    s[rel] = e.is_regular_file() ? read_text(e.path()) : std::string("<folder>");
  }
  return s;
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (auto at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) s.replace(at, from.size(), to);
  return s;
}

void write_fixtures(const TempDir& dir, const Corpus& corpus) {
  save(dir / "W.npy", MatrixXd(0.1 * pattern(4, 4, 1.0)));
  save(dir / "Win.npy", pattern(4, 1, 0.5, 1));
  save(dir / "U.npy", pattern(50, 1, 1.0, 2));
  save(dir / "Y.npy", pattern(50, 1, 1.0, 3));
  save(dir / "X.npy", pattern(50, 3, 1.0, 4));
  save(dir / "existing.npy", pattern(2, 2, 1.0, 5));  // a pre-existing output: must stay unchanged
  save(dir / "empty.npy", MatrixXd(0, 0));
  for (const auto& [name, text] : corpus.files) {
    fs::create_directories((dir.path / name).parent_path());
    std::ofstream f(dir / name, std::ios::binary);
    f << replace_all(text, "$D", dir.path.string());
  }
}

}  // namespace

TEST_CASE("every case of the bad-input corpus gives its exit code, one line naming the fault, no leftovers",
          "[cli][corpus]") {
  const Corpus corpus = read_corpus(fs::path(RCNAV_SOURCE_DIR) / "tests/cli/bad_input_corpus.txt");
  REQUIRE(corpus.cases.size() >= 50);
  int passed = 0;
  for (const auto& k : corpus.cases) {
    TempDir dir;
    write_fixtures(dir, corpus);
    const auto before = snapshot(dir.path);
    const std::string args = replace_all(k.args, "$D", dir.path.string());
    const Result r = run_rcnav(dir, args);
    INFO("bad_input_corpus.txt:" << k.line << ": rcnav " << args << "\nexit " << r.code << "\nstderr: " << r.err);
    bool ok = r.code == k.exit_code;
    if (k.exit_code != 0) {
      ok = ok && line_count(r.err) == 1 && contains(r.err, replace_all(k.fragment, "$D", dir.path.string()));
      if (!k.keep) ok = ok && snapshot(dir.path) == before;
    }
    CHECK(ok);
    passed += ok;
  }
  std::printf("bad-input corpus: %d of %zu cases pass\n", passed, corpus.cases.size());
}

namespace {

// Holds the advisory lock of `folder` as a second rcnav process would.
struct HeldLock {
  int fd = -1;
  explicit HeldLock(const fs::path& folder) {
    fs::create_directories(folder);
    fd = ::open((folder / ".rcnav.lock").c_str(), O_RDWR | O_CREAT, 0644);
    REQUIRE(fd >= 0);
    REQUIRE(::flock(fd, LOCK_EX | LOCK_NB) == 0);
    REQUIRE(::write(fd, "4242\n", 5) == 5);
  }
  ~HeldLock() { ::close(fd); }
};

}  // namespace

TEST_CASE("a locked output folder stops run, sweep, merge and reproduce with exit 2 and writes nothing",
          "[cli][lock]") {
  TempDir dir;
  const std::string out = dir / "out";
  const std::string tiny = "--set data.steps=6000 --set reservoir.size=20 --quiet";
  std::vector<std::string> commands = {
      "run ch4.event.sinar " + tiny + " --out " + out,
      "sweep ch4.event.sinar " + tiny + " --grid reservoir.leak=0.5,0.6 --out " + out,
      "reproduce --only ch4.event.sinar " + tiny + " --out " + out,
  };
  {
    HeldLock lock(out);
    for (const auto& c : commands) {
      INFO(c);
      const Result r = run_rcnav(dir, c);
      CHECK(r.code == 2);
      CHECK(line_count(r.err) == 1);
      CHECK(contains(r.err, "another rcnav process (pid 4242) is writing this folder"));
      CHECK(snapshot(out).size() == 1);  // only the lock file
    }
  }
  // merge: its output folder is locked too.
  fs::create_directories(dir.path / "shard");
  {
    std::ofstream(dir.path / "shard" / "sweep.json") << R"({"experiment": "x", "grid": [{"key": "a", "values": ["1"]}]})";
    std::ofstream(dir.path / "shard" / "points.jsonl") << R"({"point": 0, "overrides": ["a=1"], "rows": []})" << "\n";
  }
  {
    HeldLock lock(out);
    const Result r = run_rcnav(dir, "merge " + (dir / "shard") + " --out " + out);
    CHECK(r.code == 2);
    CHECK(contains(r.err, "another rcnav process"));
  }
  // Released (as the kernel does when the holder exits or is killed): the merge goes through.
  const Result r = run_rcnav(dir, "merge " + (dir / "shard") + " --out " + out);
  CHECK(r.code == 0);
  CHECK(fs::exists(fs::path(out) / "table.csv"));
}

TEST_CASE("a sweep whose point fails at run time finishes the healthy point, records the failure and retries it",
          "[cli][sweep]") {
  TempDir dir;
  const std::string out = dir / "sweep";
  // warmup 297 passes the up-front checks (3 of the 300 rows at the reservoir rate remain) and
  // fails inside the experiment (7 folds need 7 rows); point 0 is healthy. Two threads: the
  // points run side by side.
  const std::string command = "--threads 2 sweep ch4.event.sinar --set data.steps=6000 --set reservoir.size=20 --quiet "
                              "--grid reservoir.warmup=50,297 --parallel 2 --out " + out;
  Result r = run_rcnav(dir, command);
  INFO(r.err);
  REQUIRE(r.code == 2);
  CHECK(line_count(r.err) == 1);
  CHECK(contains(r.err, "1 of 2 points failed"));
  CHECK(contains(r.err, "point 1 (reservoir.warmup=297)"));
  std::string log = read_text(fs::path(out) / "points.jsonl");
  CHECK(line_count(log) == 2);
  CHECK(contains(log, R"("failed":true)"));
  CHECK(contains(log, R"("rows":[)"));
  CHECK(!fs::exists(fs::path(out) / "points" / "1"));  // the failed point's folder is gone
  CHECK(fs::exists(fs::path(out) / "points" / "0" / "results.json"));
  const std::string table = read_text(fs::path(out) / "table.csv");
  CHECK(contains(table, "\n0,50,"));
  CHECK(!contains(table, "\n1,"));
  // Resume: only the failed point runs again (and fails again); the finished one stays.
  r = run_rcnav(dir, command);
  CHECK(r.code == 2);
  log = read_text(fs::path(out) / "points.jsonl");
  CHECK(line_count(log) == 3);
  CHECK(read_text(fs::path(out) / "table.csv") == table);
  // merge refuses the incomplete grid, and merges it with --partial, saying what is missing.
  r = run_rcnav(dir, "merge " + out + " --out " + (dir / "merged"));
  CHECK(r.code == 2);
  CHECK(contains(r.err, "1 of 2 points are missing (points 1)"));
  CHECK(!fs::exists(dir / "merged"));
  r = run_rcnav(dir, "merge " + out + " --partial --out " + (dir / "merged"));
  CHECK(r.code == 0);
  CHECK(contains(r.out, "merged 1 of 2 points"));
  CHECK(contains(r.err, "1 of 2 points are missing"));
}

TEST_CASE("a new write removes the temporary files of a killed writer, never those of a live one", "[cli][leftovers]") {
  TempDir dir;
  save(dir / "W.npy", MatrixXd(0.1 * pattern(4, 4, 1.0)));
  // pid 2^30 exceeds Linux's pid_max (2^22): that process cannot exist.
  const std::string dead = dir / ".x.npy.tmp-1073741824-0";
  const std::string live = dir / (".x.npy.tmp-" + std::to_string(::getpid()) + "-0");
  std::ofstream(dead) << "partial";
  std::ofstream(live) << "partial";
  const Result r = run_rcnav(dir, "harvest --W " + (dir / "W.npy") + " --steps 3 --out " + (dir / "x.npy"));
  REQUIRE(r.code == 0);
  CHECK(!fs::exists(dead));
  CHECK(fs::exists(live));
  CHECK(load(dir / "x.npy").rows() == 3);
}

TEST_CASE("the lock of a killed holder is released: the next writer goes through", "[cli][lock]") {
  TempDir dir;
  const fs::path out = dir.path / "out";
  fs::create_directories(out);
  fs::create_directories(dir.path / "shard");
  std::ofstream(dir.path / "shard" / "sweep.json") << R"({"experiment": "x", "grid": [{"key": "a", "values": ["1"]}]})";
  std::ofstream(dir.path / "shard" / "points.jsonl") << R"({"point": 0, "overrides": ["a=1"], "rows": []})" << "\n";
  int ready[2];
  REQUIRE(::pipe(ready) == 0);
  const pid_t holder = ::fork();
  REQUIRE(holder >= 0);
  if (holder == 0) {  // a writer that holds the lock until it is killed
    const int fd = ::open((out / ".rcnav.lock").c_str(), O_RDWR | O_CREAT, 0644);
    if (fd < 0 || ::flock(fd, LOCK_EX) != 0) ::_exit(1);
    (void)!::write(ready[1], "x", 1);
    for (;;) ::pause();
  }
  char c = 0;
  REQUIRE(::read(ready[0], &c, 1) == 1);
  const std::string merge = "merge " + (dir / "shard") + " --out " + out.string();
  Result r = run_rcnav(dir, merge);
  CHECK(r.code == 2);
  CHECK(contains(r.err, "another rcnav process"));
  ::kill(holder, SIGKILL);
  int status = 0;
  REQUIRE(::waitpid(holder, &status, 0) == holder);
  REQUIRE(WIFSIGNALED(status));
  r = run_rcnav(dir, merge);
  CHECK(r.code == 0);
  CHECK(fs::exists(out / "table.csv"));
  ::close(ready[0]);
  ::close(ready[1]);
}

}  // namespace rcnav_test_cli_bad_input_corpus
