#include "appld/path_distance_map.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <utility>

namespace appld {

MapGridBlocking::MapGridBlocking(const InflationModel& inflation) : max_squared_cells_(0.0) {
  // InflationModel prices a cell by its squared cell distance n; the blocked ones form a
  // prefix of n = 1, 2, ... (cost falls with distance), ending at the first n below 253.
  const double limit = static_cast<double>(inflation.cellRadius()) * inflation.cellRadius();
  for (double n = 1.0; n <= limit; n += 1.0) {
    if (inflation.cost(std::sqrt(n) * inflation.resolution()) < kInscribedCost) break;
    max_squared_cells_ = n;
  }
  const double inv_resolution = 1.0 / inflation.resolution();
  auto rounded_blocked = [&](float d) {
    if (d <= 0.0) return true;
    const double cells = d * inv_resolution;
    return std::floor(cells * cells + 0.5) <= max_squared_cells_;
  };
  // Positive floats order as their bit patterns: bisect between a blocked one (0) and one
  // past the next squared distance.
  std::uint32_t lo = 0;
  std::uint32_t hi;
  const float beyond =
      static_cast<float>(std::sqrt(max_squared_cells_ + 2.0) * inflation.resolution());
  std::memcpy(&hi, &beyond, sizeof hi);
  while (hi - lo > 1) {
    const std::uint32_t mid = lo + (hi - lo) / 2;
    float d;
    std::memcpy(&d, &mid, sizeof d);
    (rounded_blocked(d) ? lo : hi) = mid;
  }
  std::memcpy(&max_blocked_distance_, &lo, sizeof lo);
}

std::vector<Point2> adjustPlanResolution(const std::vector<Point2>& path, PlanSpan span,
                                         double resolution) {
  std::vector<Point2> out;
  if (path.empty() || span.first > span.last || span.last >= path.size()) return out;
  const double min_sq = resolution * resolution;
  Point2 last = path[span.first];
  out.push_back(last);
  for (std::size_t i = span.first + 1; i <= span.last; ++i) {
    const Point2 p = path[i];
    const double sq = (p.x - last.x) * (p.x - last.x) + (p.y - last.y) * (p.y - last.y);
    if (sq > min_sq) {
      const int steps = static_cast<int>(std::ceil(std::sqrt(sq) / resolution));
      const double dx = (p.x - last.x) / steps, dy = (p.y - last.y) / steps;
      for (int j = 1; j < steps; ++j) out.push_back({last.x + j * dx, last.y + j * dy});
    }
    out.push_back(p);
    last = p;
  }
  return out;
}

namespace {

// The searches run on a copy of the grid framed by one blocked cell on every side, so a
// neighbour needs no bounds test. One array holds a cell's state and its distance: a
// cell the search may still enter is unreached (kUnreachable), one it must not is
// kClosed until the result is copied out.
constexpr std::uint16_t kClosed = DistanceGrid::kUnreachable - 1;

struct Framed {
  int w = 0, h = 0, stride = 0;
  std::vector<std::uint16_t> passable;  // kUnreachable or kClosed
  std::vector<std::uint16_t> dist;
  std::vector<int> queue;

  int framedIndex(int i) const { return (i / w + 1) * stride + i % w + 1; }
};

Framed& scratch() {
  thread_local Framed f;
  return f;
}

void markPassable(const Costmap& map, const MapGridBlocking& blocking,
                  const std::vector<std::uint8_t>* within_robot, Framed& f) {
  f.w = map.width();
  f.h = map.height();
  f.stride = f.w + 2;
  f.passable.assign(static_cast<std::size_t>(f.stride) * (f.h + 2), kClosed);
  const float limit = blocking.maxBlockedDistance();
  const float* d = map.distance().data();
  for (int y = 0; y < f.h; ++y) {
    const float* row = d + static_cast<std::size_t>(y) * f.w;
    std::uint16_t* out = f.passable.data() + static_cast<std::size_t>(y + 1) * f.stride + 1;
    for (int x = 0; x < f.w; ++x) out[x] = row[x] <= limit ? kClosed : DistanceGrid::kUnreachable;
    if (within_robot != nullptr) {
      const std::uint8_t* wr = within_robot->data() + static_cast<std::size_t>(y) * f.w;
      for (int x = 0; x < f.w; ++x) out[x] = wr[x] ? DistanceGrid::kUnreachable : out[x];
    }
  }
}

// Seeds a search: every seed (a cell index of the map; a seed is one whatever its cost)
// gets distance 0 and joins the queue once. Returns the queue's length.
std::size_t seedSearch(const Framed& f, const std::vector<int>& seeds, std::uint16_t* dist,
                       int* queue) {
  std::size_t tail = 0;
  for (int s : seeds) {
    const int j = f.framedIndex(s);
    if (dist[j] == 0) continue;
    dist[j] = 0;
    queue[tail++] = j;
  }
  return tail;
}

// One step of computeTargetDistance's 4-connected breadth-first search through the
// passable cells: the queue's head enters its unreached neighbours. A cell's distance is
// final when it joins the queue.
inline void expand(std::uint16_t* dist, int* queue, std::size_t& head, std::size_t& tail,
                   int stride) {
  const int i = queue[head++];
  const std::uint16_t nd = static_cast<std::uint16_t>(dist[i] + 1);
  const int nb[4] = {i - 1, i + 1, i - stride, i + stride};
  // Branch-free: whether a neighbour is still to enter is close to a coin toss.
  for (int j : nb) {
    const std::uint16_t v = dist[j];
    const bool enter = v == DistanceGrid::kUnreachable;
    dist[j] = enter ? nd : v;
    queue[tail] = j;
    tail += enter;
  }
}

void bfs(Framed& f, const std::vector<int>& seeds, DistanceGrid& out) {
  const int stride = f.stride;
  f.dist = f.passable;
  f.queue.resize(f.dist.size());
  std::uint16_t* dist = f.dist.data();
  int* queue = f.queue.data();
  std::size_t tail = seedSearch(f, seeds, dist, queue);
  for (std::size_t head = 0; head < tail;) expand(dist, queue, head, tail, stride);
  out.search.reset();
  out.dist.resize(static_cast<std::size_t>(f.w) * f.h);
  for (int y = 0; y < f.h; ++y) {
    const std::uint16_t* in = dist + static_cast<std::size_t>(y + 1) * stride + 1;
    std::uint16_t* o = out.dist.data() + static_cast<std::size_t>(y) * f.w;
    for (int x = 0; x < f.w; ++x) o[x] = in[x] == kClosed ? DistanceGrid::kUnreachable : in[x];
  }
}

}  // namespace

// The same search as bfs, run only until the cell asked for has joined the queue (or the
// queue has run dry): the cells read are near the robot, while the goal and most of the
// plan lie far from it.
class GridSearch {
 public:
  GridSearch(const Framed& f, const std::vector<int>& seeds)
      : w_(f.w), stride_(f.stride), dist_(f.passable), queue_(new int[dist_.size()]) {
    tail_ = seedSearch(f, seeds, dist_.data(), queue_.get());
  }

  std::uint16_t resolve(std::size_t i, std::vector<std::uint16_t>& out) {
    const int cell = static_cast<int>(i);
    const int j = (cell / w_ + 1) * stride_ + cell % w_ + 1;
    std::uint16_t* dist = dist_.data();
    while (dist[j] == DistanceGrid::kUnreachable && head_ < tail_)
      expand(dist, queue_.get(), head_, tail_, stride_);
    const std::uint16_t v = dist[j];
    if (v == kClosed || v == DistanceGrid::kUnreachable) return DistanceGrid::kUnreachable;
    out[i] = v;
    return v;
  }

 private:
  int w_, stride_;
  std::vector<std::uint16_t> dist_;  // framed, as in bfs
  std::unique_ptr<int[]> queue_;
  std::size_t head_ = 0, tail_ = 0;
};

std::uint16_t DistanceGrid::resolve(std::size_t i) const { return search->resolve(i, dist); }

namespace {

// The cells of the adjusted plan's first stretch inside the map, in plan order.
std::vector<int> planCells(const Costmap& map, const std::vector<Point2>& plan) {
  std::vector<int> cells;
  for (const Point2& p : plan) {
    int cx, cy;
    if (map.worldToCell(p.x, p.y, cx, cy)) {
      cells.push_back(static_cast<int>(map.index(cx, cy)));
    } else if (!cells.empty()) {
      break;
    }
  }
  return cells;
}

void resetGrid(const Costmap& map, DistanceGrid& out) {
  out.dist.assign(static_cast<std::size_t>(map.width()) * map.height(), DistanceGrid::kUnreachable);
  out.seeded = false;
  out.goal_cell = -1;
  out.search.reset();
}

void startSearch(const Costmap& map, const std::vector<int>& seeds, const Framed& f,
                 DistanceGrid& out) {
  out.dist.assign(static_cast<std::size_t>(map.width()) * map.height(), DistanceGrid::kUnreachable);
  out.seeded = true;
  out.search = std::make_shared<GridSearch>(f, seeds);
}

void pathGrid(const std::vector<int>& cells, Framed& f, DistanceGrid& out) {
  out.seeded = true;
  out.goal_cell = -1;
  bfs(f, cells, out);
}

void goalGrid(const std::vector<int>& cells, Framed& f, DistanceGrid& out) {
  out.seeded = true;
  out.goal_cell = cells.back();
  bfs(f, {cells.back()}, out);
}

// computePathGrid, or with `lazy` startPathGrid.
void searchPathGrid(const Costmap& map, const std::vector<Point2>& adjusted_plan,
                    const MapGridBlocking& blocking, const std::vector<std::uint8_t>* within_robot,
                    DistanceGrid& out, bool lazy) {
  const std::vector<int> cells = planCells(map, adjusted_plan);
  if (cells.empty()) return resetGrid(map, out);
  Framed& f = scratch();
  markPassable(map, blocking, within_robot, f);
  if (!lazy) return pathGrid(cells, f, out);
  startSearch(map, cells, f, out);
  out.goal_cell = -1;
}

}  // namespace

void computePathGrid(const Costmap& map, const std::vector<Point2>& adjusted_plan,
                     const MapGridBlocking& blocking, const std::vector<std::uint8_t>* within_robot,
                     DistanceGrid& out) {
  searchPathGrid(map, adjusted_plan, blocking, within_robot, out, false);
}

void openPathGrid(const Costmap& map, const MapGridBlocking& blocking,
                  const std::vector<std::uint8_t>& within_robot,
                  const std::vector<std::size_t>& opened, const DistanceGrid& base,
                  DistanceGrid& out) {
  if (base.search) throw Error("openPathGrid: the base grid is lazy");
  out.search.reset();
  out.dist = base.dist;
  out.seeded = base.seeded;
  out.goal_cell = base.goal_cell;
  if (!base.seeded) return;
  const int w = map.width(), h = map.height();
  auto passable = [&](int j) {
    const auto cell = static_cast<std::size_t>(j);
    return within_robot[cell] || !blocking.blocked(map, cell);
  };
  auto neighbours = [&](int i, int(&nb)[4]) {
    const int x = i % w, y = i / w;
    nb[0] = x > 0 ? i - 1 : -1;
    nb[1] = x + 1 < w ? i + 1 : -1;
    nb[2] = y > 0 ? i - w : -1;
    nb[3] = y + 1 < h ? i + w : -1;
  };
  // Each opened cell's distance through the cells the base search reached (opened cells
  // are mutually relaxed below), sorted; then a breadth-first pass that always takes the
  // smaller of the sorted list's and its own queue's heads, so cells leave in order of
  // distance and each keeps the first (smallest) value it gets.
  std::vector<std::pair<std::uint16_t, int>> starts;
  for (std::size_t c : opened) {
    const int i = static_cast<int>(c);
    if (out.dist[i] != DistanceGrid::kUnreachable) continue;
    int nb[4];
    neighbours(i, nb);
    std::uint32_t best = DistanceGrid::kUnreachable;
    for (int j : nb) {
      if (j >= 0 && base.dist[j] != DistanceGrid::kUnreachable)
        best = std::min<std::uint32_t>(best, base.dist[j] + 1u);
    }
    if (best != DistanceGrid::kUnreachable) starts.push_back({static_cast<std::uint16_t>(best), i});
  }
  std::sort(starts.begin(), starts.end());
  std::vector<int> queue;
  std::size_t head = 0, next_start = 0;
  while (head < queue.size() || next_start < starts.size()) {
    int i;
    if (next_start < starts.size() &&
        (head == queue.size() || starts[next_start].first <= out.dist[queue[head]])) {
      const auto [d, cell] = starts[next_start++];
      if (d >= out.dist[cell]) continue;
      out.dist[cell] = d;
      i = cell;
    } else {
      i = queue[head++];
    }
    int nb[4];
    neighbours(i, nb);
    const std::uint16_t nd = static_cast<std::uint16_t>(out.dist[i] + 1);
    for (int j : nb) {
      if (j < 0 || nd >= out.dist[j] || !passable(j)) continue;
      out.dist[j] = nd;
      queue.push_back(j);
    }
  }
}

void computeGoalGrid(const Costmap& map, const std::vector<Point2>& adjusted_plan,
                     const MapGridBlocking& blocking, DistanceGrid& out) {
  const std::vector<int> cells = planCells(map, adjusted_plan);
  if (cells.empty()) return resetGrid(map, out);
  Framed& f = scratch();
  markPassable(map, blocking, nullptr, f);
  goalGrid(cells, f, out);
}

namespace {

// What both grids start from: the plan's cells and this thread's framed passable cells.
// Without a plan cell inside the map both grids are unseeded and `cells` is empty.
Framed& prepareBoth(const Costmap& map, const std::vector<Point2>& adjusted_plan,
                    const MapGridBlocking& blocking, MapGrids& out, std::vector<int>& cells) {
  cells = planCells(map, adjusted_plan);
  Framed& f = scratch();
  if (cells.empty()) {
    resetGrid(map, out.path);
    resetGrid(map, out.goal);
  } else {
    markPassable(map, blocking, nullptr, f);
  }
  return f;
}

}  // namespace

void computeMapGrids(const Costmap& map, const std::vector<Point2>& adjusted_plan,
                     const MapGridBlocking& blocking, MapGrids& out) {
  std::vector<int> cells;
  Framed& f = prepareBoth(map, adjusted_plan, blocking, out, cells);
  if (cells.empty()) return;
  pathGrid(cells, f, out.path);
  goalGrid(cells, f, out.goal);
}

void startMapGrids(const Costmap& map, const std::vector<Point2>& adjusted_plan,
                   const MapGridBlocking& blocking, MapGrids& out) {
  std::vector<int> cells;
  const Framed& f = prepareBoth(map, adjusted_plan, blocking, out, cells);
  if (cells.empty()) return;
  startSearch(map, cells, f, out.path);
  out.path.goal_cell = -1;
  startSearch(map, {cells.back()}, f, out.goal);
  out.goal.goal_cell = cells.back();
}

void startPathGrid(const Costmap& map, const std::vector<Point2>& adjusted_plan,
                   const MapGridBlocking& blocking, const std::vector<std::uint8_t>* within_robot,
                   DistanceGrid& out) {
  searchPathGrid(map, adjusted_plan, blocking, within_robot, out, true);
}

namespace {

MapGridCache::PackedGrid pack(const DistanceGrid& grid, int width) {
  MapGridCache::PackedGrid out;
  out.width = width;
  out.seeded = grid.seeded;
  out.goal_cell = grid.goal_cell;
  const int rows = width > 0 ? static_cast<int>(grid.dist.size()) / width : 0;
  out.row_base.resize(rows);
  out.offset.resize(grid.dist.size());
  for (int y = 0; y < rows; ++y) {
    const std::uint16_t* in = grid.dist.data() + static_cast<std::size_t>(y) * width;
    std::uint16_t lo = DistanceGrid::kUnreachable, hi = 0;
    for (int x = 0; x < width; ++x) {
      if (in[x] == DistanceGrid::kUnreachable) continue;
      lo = std::min(lo, in[x]);
      hi = std::max(hi, in[x]);
    }
    std::uint8_t* o = out.offset.data() + static_cast<std::size_t>(y) * width;
    if (lo != DistanceGrid::kUnreachable && hi - lo >= MapGridCache::PackedGrid::kFar) {
      out.row_base[y] = DistanceGrid::kUnreachable;
      out.wide.insert(out.wide.end(), in, in + width);
      continue;
    }
    out.row_base[y] = lo == DistanceGrid::kUnreachable ? 0 : lo;
    for (int x = 0; x < width; ++x) {
      o[x] = in[x] == DistanceGrid::kUnreachable ? MapGridCache::PackedGrid::kFar
                                                 : static_cast<std::uint8_t>(in[x] - lo);
    }
  }
  out.offset.shrink_to_fit();
  return out;
}

void unpack(const MapGridCache::PackedGrid& in, DistanceGrid& out) {
  out.seeded = in.seeded;
  out.goal_cell = in.goal_cell;
  const int width = in.width;
  out.dist.resize(in.offset.size());
  const std::uint16_t* wide = in.wide.data();
  for (std::size_t y = 0; y < in.row_base.size(); ++y) {
    std::uint16_t* o = out.dist.data() + y * width;
    const std::uint16_t base = in.row_base[y];
    if (base == DistanceGrid::kUnreachable) {
      std::memcpy(o, wide, static_cast<std::size_t>(width) * sizeof(std::uint16_t));
      wide += width;
      continue;
    }
    const std::uint8_t* off = in.offset.data() + y * width;
    int x = 0;
#if defined(__SSE2__)
    // Sixteen cells at a time: kFar bytes widen to 0xFFFF (kUnreachable) masks that the
    // sums are or-ed with; the others are base + offset, below 0xFFFF (pack checks).
    static_assert(DistanceGrid::kUnreachable == 0xFFFF && MapGridCache::PackedGrid::kFar == 0xFF);
    const __m128i zero = _mm_setzero_si128(), far = _mm_set1_epi8(static_cast<char>(0xFF));
    const __m128i wide_base = _mm_set1_epi16(static_cast<short>(base));
    for (; x + 16 <= width; x += 16) {
      const __m128i b = _mm_loadu_si128(reinterpret_cast<const __m128i*>(off + x));
      const __m128i is_far = _mm_cmpeq_epi8(b, far);
      const __m128i lo = _mm_or_si128(_mm_add_epi16(_mm_unpacklo_epi8(b, zero), wide_base),
                                      _mm_unpacklo_epi8(is_far, is_far));
      const __m128i hi = _mm_or_si128(_mm_add_epi16(_mm_unpackhi_epi8(b, zero), wide_base),
                                      _mm_unpackhi_epi8(is_far, is_far));
      _mm_storeu_si128(reinterpret_cast<__m128i*>(o + x), lo);
      _mm_storeu_si128(reinterpret_cast<__m128i*>(o + x + 8), hi);
    }
#endif
    for (; x < width; ++x) {
      o[x] = off[x] == MapGridCache::PackedGrid::kFar ? DistanceGrid::kUnreachable
                                                      : static_cast<std::uint16_t>(base + off[x]);
    }
  }
}

std::size_t packedBytes(const MapGridCache::PackedGrid& g) {
  return g.row_base.size() * sizeof(std::uint16_t) + g.offset.size() +
         g.wide.size() * sizeof(std::uint16_t);
}

// The grids this thread was last handed, and from which entry.
struct Unpacked {
  std::uint64_t id = 0;
  MapGrids grids;
};

Unpacked& unpacked() {
  thread_local Unpacked u;
  return u;
}

std::atomic<std::uint64_t> next_entry_id{1};

}  // namespace

MapGridCache::~MapGridCache() {
  const Entry* e = head_.load(std::memory_order_acquire);
  while (e != nullptr) {
    const Entry* next = e->next;
    delete e;
    e = next;
  }
}

const MapGridCache::Entry* MapGridCache::find(int key, PlanSpan span) const {
  for (const Entry* e = head_.load(std::memory_order_acquire); e != nullptr; e = e->next) {
    if (e->key == key && e->span == span) return e;
  }
  return nullptr;
}

const MapGrids& MapGridCache::get(const Costmap& map, const std::vector<Point2>& path,
                                  const MapGridBlocking& blocking, PlanSpan span) const {
  if (lazy_) {
    if (const Entry* hit = find(blocking.key(), span)) return hit->lazy;
    auto entry = std::make_unique<Entry>();
    entry->key = blocking.key();
    entry->span = span;
    entry->id = 0;
    startMapGrids(map, adjustPlanResolution(path, span, map.resolution()), blocking, entry->lazy);
    entry->next = head_.load(std::memory_order_relaxed);
    head_.store(entry.get(), std::memory_order_release);
    return entry.release()->lazy;
  }
  Unpacked& u = unpacked();
  const Entry* hit = find(blocking.key(), span);
  if (hit == nullptr) {
    std::lock_guard<std::mutex> lock(mutex_);
    hit = find(blocking.key(), span);
    if (hit == nullptr) {
      auto entry = std::make_unique<Entry>();
      entry->key = blocking.key();
      entry->span = span;
      entry->id = next_entry_id.fetch_add(1, std::memory_order_relaxed);
      computeMapGrids(map, adjustPlanResolution(path, span, map.resolution()), blocking, u.grids);
      entry->path = pack(u.grids.path, map.width());
      entry->goal = pack(u.grids.goal, map.width());
      entry->next = head_.load(std::memory_order_relaxed);
      u.id = entry->id;
      head_.store(entry.release(), std::memory_order_release);
      return u.grids;
    }
  }
  if (u.id != hit->id) {
    unpack(hit->path, u.grids.path);
    unpack(hit->goal, u.grids.goal);
    u.id = hit->id;
  }
  return u.grids;
}

std::size_t MapGridCache::memoryBytes() const {
  std::size_t bytes = 0;
  for (const Entry* e = head_.load(std::memory_order_acquire); e != nullptr; e = e->next)
    bytes += packedBytes(e->path) + packedBytes(e->goal);
  return bytes;
}

}  // namespace appld
