#include "ch4/fallback_worlds.hpp"

#include <algorithm>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "rcnav/kernels/random.hpp"

namespace rcnav::experiments::ch4 {
namespace {

std::string header(std::string_view name, double w, double h, double sx, double sy, double heading,
                   std::string_view policy, std::string_view what) {
  return fmt::format(
      "[map]\nname = \"{}\"\nunit = \"du\"\nsize = [{}, {}]\ndescription = \"rcnav chapter 4 stand-in: {}\"\n"
      "[start]\nat = [{}, {}]\nheading_deg = {}\n[targets]\npolicy = \"{}\"\n",
      name, w, h, what, sx, sy, heading, policy);
}
std::string wall_rect(double x0, double y0, double x1, double y1) {
  return fmt::format("[[wall]]\nrect = [{}, {}, {}, {}]\n", x0, y0, x1, y1);
}
std::string wall_line(double x0, double y0, double x1, double y1) {
  return fmt::format("[[wall]]\npoints = [[{}, {}], [{}, {}]]\nclosed = false\n", x0, y0, x1, y1);
}
std::string target(std::string_view name, double x0, double y0, double x1, double y1) {
  return fmt::format("[[target]]\nname = \"{}\"\nrect = [{}, {}, {}, {}]\n", name, x0, y0, x1, y1);
}
std::string location(int label, double x, double y) {
  return fmt::format("[[location]]\nlabel = {}\nat = [{}, {}]\n", label, x, y);
}

// S3: a corridor 900 x 80 d.u. with a target at each end and a blinking obstacle across its
// middle; events: 1 entering the left end area heading west, 2 passing x = 300 heading east,
// 3 passing x = 700 heading west (the mirror of 2), 4 entering the right end area heading east.
std::string s3() {
  std::string m = header("S3", 1000, 200, 300, 100, 0, "restore_others", "corridor, blinking obstacle, 4 events");
  m += wall_rect(50, 60, 950, 140);
  m += target("left", 58, 90, 70, 110) + target("right", 930, 90, 942, 110);
  m += "[[blinker]]\nname = \"middle\"\nrect = [492, 62, 508, 138]\non_steps = [1000, 6000]\noff_steps = [1000, 6000]\n"
       "start_on = false\n";
  m += "[[event]]\nlabel = 1\nname = \"left end, westward\"\nrect = [50, 60, 200, 140]\nheading_deg = [135, -135]\n"
       "duration = 200\n";
  m += "[[event]]\nlabel = 2\nname = \"x = 300, eastward\"\nrect = [290, 60, 310, 140]\nheading_deg = [-45, 45]\n"
       "duration = 200\n";
  m += "[[event]]\nlabel = 3\nname = \"x = 700, westward\"\nrect = [690, 60, 710, 140]\nheading_deg = [135, -135]\n"
       "duration = 200\n";
  m += "[[event]]\nlabel = 4\nname = \"right end, eastward\"\nrect = [800, 60, 950, 140]\nheading_deg = [-45, 45]\n"
       "duration = 200\n";
  return m;
}

// S4: a long T-maze: an 80 d.u. wide stem of 780 d.u. (longer than the 300 d.u. sensor range)
// and two arms; targets at both arm ends and at the stem end, one visible at a time.
std::string s4() {
  std::string m = header("S4", 780, 900, 390, 400, 90, "one_random", "long T-maze");
  m += "[[wall]]\npoints = [[350, 20], [430, 20], [430, 800], [760, 800], [760, 880], [20, 880], [20, 800], "
       "[350, 800]]\n";
  m += target("left arm", 25, 825, 37, 855) + target("right arm", 743, 825, 755, 855) +
       target("stem end", 375, 25, 405, 37);
  int label = 1;
  for (double y = 60; y < 800; y += 120) m += location(label++, 390, y);
  for (double x = 60; x < 760; x += 120) m += location(label++, x, 840);
  return m;
}

// S5: four 300 x 300 rooms joined by doors; blinking obstacles in two doors; 4 targets, one
// visible at a time; 36 locations on a 100 d.u. grid.
std::string s5() {
  std::string m = header("S5", 600, 600, 150, 150, 0, "one_random", "four rooms, two blinking doors");
  m += wall_rect(0, 0, 600, 600);
  m += wall_line(300, 0, 300, 120) + wall_line(300, 200, 300, 400) + wall_line(300, 480, 300, 600);
  m += wall_line(0, 300, 120, 300) + wall_line(200, 300, 400, 300) + wall_line(480, 300, 600, 300);
  m += "[[blinker]]\nname = \"door A\"\nrect = [295, 122, 305, 198]\non_steps = [2000, 8000]\noff_steps = [2000, "
       "8000]\n";
  m += "[[blinker]]\nname = \"door B\"\nrect = [402, 295, 478, 305]\non_steps = [2000, 8000]\noff_steps = [2000, "
       "8000]\nstart_on = false\n";
  m += target("room 1", 20, 20, 35, 35) + target("room 2", 565, 20, 580, 35) + target("room 3", 20, 565, 35, 580) +
       target("room 4", 565, 565, 580, 580);
  int label = 1;
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) m += location(label++, 50 + 100 * c, 50 + 100 * r);
  return m;
}

// A maze on a cols x rows grid of cells: a seeded depth-first spanning tree, then `extra`
// more walls removed so the maze has loops (a reactive explorer then covers it better).
// open[(cell, dir)] = passage; dirs 0 E, 1 N. Cells in `blocked` are solid.
struct Maze {
  int cols, rows;
  std::vector<bool> east, north;  // passage to the east / north neighbour of each cell
};

Maze make_maze(int cols, int rows, std::uint64_t seed, int extra, const std::vector<bool>& blocked) {
  Maze m{cols, rows, std::vector<bool>(static_cast<std::size_t>(cols * rows), false),
         std::vector<bool>(static_cast<std::size_t>(cols * rows), false)};
  Rng rng(seed);
  std::vector<bool> seen(static_cast<std::size_t>(cols * rows), false);
  auto free = [&](int c, int r) { return c >= 0 && r >= 0 && c < cols && r < rows && !blocked[static_cast<std::size_t>(r * cols + c)]; };
  auto open = [&](int c, int r, int dc, int dr) {
    if (dc == 1) m.east[static_cast<std::size_t>(r * cols + c)] = true;
    if (dc == -1) m.east[static_cast<std::size_t>(r * cols + c - 1)] = true;
    if (dr == 1) m.north[static_cast<std::size_t>(r * cols + c)] = true;
    if (dr == -1) m.north[static_cast<std::size_t>((r - 1) * cols + c)] = true;
  };
  std::vector<std::pair<int, int>> stack = {{0, 0}};
  seen[0] = true;
  const int dirs[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  while (!stack.empty()) {
    auto [c, r] = stack.back();
    std::vector<int> options;
    for (int d = 0; d < 4; ++d) {
      const int nc = c + dirs[d][0], nr = r + dirs[d][1];
      if (free(nc, nr) && !seen[static_cast<std::size_t>(nr * cols + nc)]) options.push_back(d);
    }
    if (options.empty()) {
      stack.pop_back();
      continue;
    }
    const int d = options[rng.below(options.size())];
    open(c, r, dirs[d][0], dirs[d][1]);
    seen[static_cast<std::size_t>((r + dirs[d][1]) * cols + c + dirs[d][0])] = true;
    stack.push_back({c + dirs[d][0], r + dirs[d][1]});
  }
  for (int k = 0; k < extra; ++k) {
    const int c = static_cast<int>(rng.below(static_cast<std::uint64_t>(cols))),
              r = static_cast<int>(rng.below(static_cast<std::uint64_t>(rows)));
    const int d = static_cast<int>(rng.below(2));
    if (free(c, r) && free(c + (d == 0), r + (d == 1))) open(c, r, d == 0 ? 1 : 0, d == 1 ? 1 : 0);
  }
  return m;
}

// Walls of a maze of w x h cells whose lower-left corner is (x0, y0); solid cells are boxed.
std::string maze_walls(const Maze& m, double x0, double y0, double w, double h, const std::vector<bool>& blocked) {
  std::string s = wall_rect(x0, y0, x0 + m.cols * w, y0 + m.rows * h);
  for (int r = 0; r < m.rows; ++r)
    for (int c = 0; c < m.cols; ++c) {
      const auto i = static_cast<std::size_t>(r * m.cols + c);
      if (blocked[i]) {
        s += wall_rect(x0 + c * w, y0 + r * h, x0 + (c + 1) * w, y0 + (r + 1) * h);
        continue;
      }
      if (c + 1 < m.cols && !m.east[i] && !blocked[i + 1])
        s += wall_line(x0 + (c + 1) * w, y0 + r * h, x0 + (c + 1) * w, y0 + (r + 1) * h);
      if (r + 1 < m.rows && !m.north[i] && !blocked[i + static_cast<std::size_t>(m.cols)])
        s += wall_line(x0 + c * w, y0 + (r + 1) * h, x0 + (c + 1) * w, y0 + (r + 1) * h);
    }
  return s;
}

// Locations at the free cell centres, labelled row by row in a serpentine order, so labels
// are consecutive along corridors and high labels form one region (Sec. 4.4.5.4, ch. 7).
std::string maze_locations(const Maze& m, double x0, double y0, double w, double h, const std::vector<bool>& blocked) {
  std::string s;
  int label = 1;
  for (int r = 0; r < m.rows; ++r)
    for (int k = 0; k < m.cols; ++k) {
      const int c = r % 2 == 0 ? k : m.cols - 1 - k;
      if (blocked[static_cast<std::size_t>(r * m.cols + c)]) continue;
      s += location(label++, x0 + (c + 0.5) * w, y0 + (r + 0.5) * h);
    }
  return s;
}

// S6: an 800 x 600 d.u. maze of 8 x 8 cells (100 x 75 d.u.), 64 locations at the cell
// centres; a target in two far corners keeps the explorer crossing the maze.
std::string s6(bool movers) {
  const std::vector<bool> none(64, false);
  const Maze maze = make_maze(8, 8, 6006, 14, none);
  std::string m = header(movers ? "S6mov" : "S6", 800, 600, 50, 37.5, 0, "one_random",
                         movers ? "8 x 8 maze, 64 locations, 11 slow moving obstacles" : "8 x 8 maze, 64 locations");
  m += maze_walls(maze, 0, 0, 100, 75, none);
  m += target("north-east", 770, 560, 785, 575) + target("south-west", 15, 15, 25, 25) +
       target("north-west", 15, 560, 25, 575) + target("south-east", 770, 15, 785, 25);
  m += maze_locations(maze, 0, 0, 100, 75, none);
  if (movers) {
    const int cells[11][2] = {{2, 1}, {5, 1}, {7, 2}, {1, 3}, {4, 3}, {6, 4}, {2, 5}, {5, 5}, {0, 6}, {3, 7}, {6, 7}};
    for (const auto& c : cells)
      m += fmt::format("[[mover]]\nat = [{}, {}]\nradius = 8\nspeed = 0.1\nturn_std_deg = 10\nsides = 8\n",
                       100 * c[0] + 50, 75 * c[1] + 37.5);
  }
  return m;
}

// S7: a mirror-symmetric maze of 5 x 6 cells (100 x 100 d.u.) whose left half is mirrored to
// the right, one solid cell on the axis: 29 locations in look-alike areas.
std::string s7() {
  const int cols = 5, rows = 6;
  std::vector<bool> blocked(static_cast<std::size_t>(cols * rows), false);
  blocked[static_cast<std::size_t>(5 * cols + 2)] = true;
  Maze maze = make_maze(cols, rows, 7007, 5, blocked);
  // Mirror the left half (columns 0, 1 and the axis column's west side) onto the right.
  for (int r = 0; r < rows; ++r) {
    auto at = [&](int c) { return static_cast<std::size_t>(r * cols + c); };
    maze.east[at(3)] = maze.east[at(0)];  // 3|4 mirrors 0|1
    maze.east[at(2)] = maze.east[at(1)];  // 2|3 mirrors 1|2
    maze.north[at(3)] = maze.north[at(1)];
    maze.north[at(4)] = maze.north[at(0)];
  }
  // Mirroring may cut cells off: open mirrored pairs of walls until every free cell is reached.
  auto idx = [&](int c, int r) { return static_cast<std::size_t>(r * cols + c); };
  for (;;) {
    std::vector<bool> reached(blocked.size(), false);
    std::vector<std::pair<int, int>> queue = {{0, 0}};
    reached[0] = true;
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const auto [c, r] = queue[q];
      const std::pair<int, int> next[4] = {{c + 1, r}, {c - 1, r}, {c, r + 1}, {c, r - 1}};
      for (const auto& [nc, nr] : next) {
        if (nc < 0 || nr < 0 || nc >= cols || nr >= rows || blocked[idx(nc, nr)] || reached[idx(nc, nr)]) continue;
        const bool open = nc != c ? maze.east[idx(std::min(c, nc), r)] : maze.north[idx(c, std::min(r, nr))];
        if (open) reached[idx(nc, nr)] = true, queue.push_back({nc, nr});
      }
    }
    bool joined = false;
    for (int r = 0; r < rows && !joined; ++r)
      for (int c = 0; c + 1 < cols && !joined; ++c) {
        if (blocked[idx(c, r)] || blocked[idx(c + 1, r)] || reached[idx(c, r)] == reached[idx(c + 1, r)]) continue;
        maze.east[idx(c, r)] = maze.east[idx(3 - c, r)] = true;  // a wall and its mirror image
        joined = true;
      }
    for (int r = 0; r + 1 < rows && !joined; ++r)
      for (int c = 0; c < cols && !joined; ++c) {
        if (blocked[idx(c, r)] || blocked[idx(c, r + 1)] || reached[idx(c, r)] == reached[idx(c, r + 1)]) continue;
        maze.north[idx(c, r)] = maze.north[idx(4 - c, r)] = true;
        joined = true;
      }
    if (!joined) break;
  }
  std::string m = header("S7", 500, 600, 50, 50, 90, "one_random", "mirror-symmetric maze, 29 locations");
  m += maze_walls(maze, 0, 0, 100, 100, blocked);
  m += target("north-west", 15, 575, 25, 585) + target("north-east", 475, 575, 485, 585) +
       target("south-west", 15, 15, 25, 25) + target("south-east", 475, 15, 485, 25);
  m += maze_locations(maze, 0, 0, 100, 100, blocked);
  return m;
}

}  // namespace

std::optional<std::string> fallback_world_toml(std::string_view name) {
  if (name == "S3") return s3();
  if (name == "S4") return s4();
  if (name == "S5") return s5();
  if (name == "S6") return s6(false);
  if (name == "S6mov") return s6(true);
  if (name == "S7") return s7();
  return std::nullopt;
}

}  // namespace rcnav::experiments::ch4
