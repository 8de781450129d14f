#include "lines/line_finder.h"

#include <cmath>

namespace rangebrep::lines_internal {
namespace {

constexpr int kMaxRefits = 4;
constexpr double kSettledPx = 0.05;
constexpr int kOrientationSamples = 32;

int FloorInt(double x) {
  const int i = static_cast<int>(x);
  return i - (x < i);
}
int CeilInt(double x) {
  const int i = static_cast<int>(x);
  return i + (x > i);
}

}  // namespace

// The jump pixels within max_distance_px of the line (sorted along it) and,
// if band, those farther but within suppress_distance_px (unsorted); only
// rows (or columns, for a line nearer horizontal) lo..hi.
void LineFinder::Collect(const Eigen::Vector3d& line, int line_k, int lo,
                         int hi, HitList* hits, HitList* band) {
  hits->clear();
  HitList* far = band != nullptr ? band : &b_.sorted;  // a scratch sink
  far->clear();
  const double a = line.x(), b = line.y(), c = line.z();
  const double near = options_.max_distance_px;
  const double distance =
      band != nullptr ? std::max(near, options_.suppress_distance_px) : near;
  const int w = s_.width();
  const bool by_rows = std::abs(a) >= std::abs(b);  // nearer vertical
  const int major_size = by_rows ? s_.height() : s_.width();
  const int minor_size = by_rows ? s_.width() : s_.height();
  const double minor_coef = by_rows ? b : a;  // in the line equation
  const double major_in_eq = by_rows ? a : b;
  lo = std::max(lo, 0);
  hi = std::min(hi, major_size - 1);
  const double half = distance / std::abs(major_in_eq);
  const uint16_t* pixel_theta = s_.pixel_theta();
  const uint8_t* claimed = s_.claimed();
  const uint8_t* blocks = s_.blocks();
  const int blocks_wide = s_.blocks_wide();
  // minor steps 1, major steps w or 1.
  const int minor_stride = by_rows ? 1 : w, major_stride = by_rows ? w : 1;
  const float du = by_rows ? 1.0f : 0.0f, dv = by_rows ? 0.0f : 1.0f;
  // The line crosses row (column) m at minor coordinate m0.
  const double slope = -minor_coef / major_in_eq;
  double m0 = -(minor_coef * lo + c) / major_in_eq;
  for (int m = lo; m <= hi; ++m, m0 += slope) {
    const int from = std::max(0, CeilInt(m0 - half));
    const int to = std::min(minor_size - 1, FloorInt(m0 + half));
    if (from > to) continue;
    {  // Skip the row (column) where its blocks have no jump pixel.
      constexpr int kShift = HoughSpace::kBlockShift;
      const int mb = m >> kShift;
      bool any = false;
      for (int nb = from >> kShift; nb <= to >> kShift; ++nb) {
        any |= blocks[by_rows ? mb * blocks_wide + nb : nb * blocks_wide + mb];
      }
      if (!any) continue;
    }
    Hit* out_near = hits->Reserve(to - from + 1);
    Hit* out_far = far->Reserve(to - from + 1);
    const int u0 = by_rows ? from : m, v0 = by_rows ? m : from;
    float t = static_cast<float>(-b * u0 + a * v0);
    float d = static_cast<float>(a * u0 + b * v0 + c);
    const float dt = static_cast<float>(-b * du + a * dv);
    const float dd = static_cast<float>(a * du + b * dv);
    int i = m * major_stride + from * minor_stride;
    int u = u0, v = v0;
    // Branch-free: write every pixel, advance past the jump pixels.
    for (int n = from; n <= to; ++n) {
      const uint16_t k = pixel_theta[i];
      Hit hit;
      hit.t = t;
      hit.u = static_cast<int16_t>(u);
      hit.v = static_cast<int16_t>(v);
      hit.index = i;
      const int apart = s_.WindowsApart(k, line_k);
      hit.compatible = apart == 0;
      hit.own = hit.compatible && !claimed[i];
      hit.akin = apart <= 1;
      const bool jump = k != kNotJump;
      const bool is_near = std::abs(d) <= static_cast<float>(near);
      *out_near = hit;
      out_near += jump && is_near;
      *out_far = hit;
      out_far += jump && !is_near;
      t += dt;
      d += dd;
      i += minor_stride;
      u += by_rows ? 1 : 0;
      v += by_rows ? 0 : 1;
    }
    hits->Commit(out_near);
    far->Commit(out_far);
  }
  SortAlong(hits);
}

// Sorts hits by whole pixels of t (a counting sort). Finer order is not
// needed: Split's gaps (>= 1 pixel) never fall inside a pixel.
void LineFinder::SortAlong(HitList* hits) {
  const int n = hits->size();
  if (n == 0) return;
  float t_min = (*hits)[0].t, t_max = t_min;
  for (const Hit& hit : *hits) {
    t_min = std::min(t_min, hit.t);
    t_max = std::max(t_max, hit.t);
  }
  hits->set_origin(t_min);
  if (n < 2) return;
  const int buckets = static_cast<int>(t_max - t_min) + 1;
  std::vector<int>& start = b_.bucket_start;
  start.assign(buckets + 1, 0);
  for (const Hit& hit : *hits) ++start[static_cast<int>(hit.t - t_min) + 1];
  for (int k = 0; k < buckets; ++k) start[k + 1] += start[k];
  HitList& sorted = b_.sorted;
  sorted.clear();
  Hit* out = sorted.Reserve(n);
  for (const Hit& hit : *hits) {
    out[start[static_cast<int>(hit.t - t_min)]++] = hit;
  }
  sorted.Commit(out + n);
  sorted.set_origin(t_min);
  hits->Swap(sorted);
}

// Splits at gaps (the thesis's start and end point per line); any jump
// pixel bridges a gap (e.g. where another edge crosses), but runs end at
// compatible pixels. Hits of one whole pixel of t go together: the gap to
// them is from the running maximum to their minimum.
const std::vector<Run>& LineFinder::Split(const HitList& hits) {
  std::vector<Run>& runs = b_.runs;
  runs.clear();
  const int n = hits.size();
  if (n == 0) return runs;
  const float gap = static_cast<float>(options_.max_gap_pixels);
  Run run;
  run.t_lo = run.t_hi = hits[0].t;
  for (int g = 0; g < n;) {
    // The group of hits in g's whole pixel of t.
    const float bucket_end =
        hits.origin() + std::floor(hits[g].t - hits.origin()) + 1.0f;
    float g_lo = hits[g].t, g_hi = hits[g].t;
    int e = g + 1;
    for (; e < n && hits[e].t < bucket_end; ++e) {
      g_lo = std::min(g_lo, hits[e].t);
      g_hi = std::max(g_hi, hits[e].t);
    }
    if (g > 0 && g_lo - run.t_hi > gap) {
      run.end = g;
      if (run.own > 0) runs.push_back(run);
      run = Run();
      run.begin = g;
      run.t_lo = g_lo;
      run.t_hi = g_hi;
    }
    run.t_lo = std::min(run.t_lo, g_lo);
    run.t_hi = std::max(run.t_hi, g_hi);
    for (int j = g; j < e; ++j) {
      const Hit& h = hits[j];
      if (!h.compatible) continue;
      if (run.first_compatible < 0 || h.t < hits[run.first_compatible].t) {
        run.first_compatible = j;
      }
      if (run.last_compatible < 0 || h.t > hits[run.last_compatible].t) {
        run.last_compatible = j;
      }
      run.own += h.own;
    }
    g = e;
  }
  run.end = n;
  if (run.own > 0) runs.push_back(run);
  return runs;
}

namespace {

LineMoments::Fit FitOwn(const HitList& hits, const Run& run) {
  const Hit& origin = hits[run.first_compatible];
  LineMoments moments(Eigen::Vector2d(origin.u, origin.v));
  for (int j = run.begin; j < run.end; ++j) {
    if (hits[j].own) moments.Add(hits[j].u, hits[j].v);
  }
  return moments.Solve();
}

}  // namespace

// The run around the centroid of the pixels fitted before.
bool LineFinder::Choose(const LineMoments::Fit& fit, const HitList& hits,
                        Run* chosen) {
  const double tc =
      -fit.line.y() * fit.centroid.x() + fit.line.x() * fit.centroid.y();
  bool found = false;
  double best = 0.0;
  for (const Run& r : Split(hits)) {
    const double d =
        tc < r.t_lo ? r.t_lo - tc : (tc > r.t_hi ? tc - r.t_hi : 0);
    if (!found || d < best) {
      *chosen = r;
      best = d;
      found = true;
    }
  }
  return found;
}

// Refits the run (in run_hits) by total least squares, recollecting the
// pixels around the refit line until it settles. The centring fits also
// take the band hits along the run (up to suppress_distance_px), so a band
// wider than the collection cut off by an off-centre line still centres in
// a step or two; the final line fits the run's own pixels. The final
// collection is in best_hits, its band in best_band.
bool LineFinder::Refine(const Run& run, int cell, JumpLine* out) {
  LineMoments::Fit fit = FitOwn(b_.run_hits, run);
  if (!fit.ok) return false;
  // Pixels that lie along another line, crossed by the cell's: that line
  // is its own cell's.
  if (!s_.Compatible(s_.ThetaCell(std::atan2(fit.line.y(), fit.line.x())),
                     s_.CellThetaIndex(cell))) {
    return false;
  }
  const Hit& r0 = b_.run_hits[run.first_compatible];
  const Hit& r1 = b_.run_hits[run.last_compatible];
  // Recollect only around the run, unless it reaches the range's end.
  Eigen::Vector2i extent_lo(std::min(r0.u, r1.u), std::min(r0.v, r1.v));
  Eigen::Vector2i extent_hi(std::max(r0.u, r1.u), std::max(r0.v, r1.v));
  const int reach = static_cast<int>(std::ceil(options_.max_gap_pixels)) + 2;
  Run best;
  for (int iteration = 0; iteration < kMaxRefits; ++iteration) {
    const double a = fit.line.x(), b = fit.line.y();
    const int line_k = s_.ThetaCell(std::atan2(b, a));
    const bool by_rows = std::abs(a) >= std::abs(b);
    const int major_size = by_rows ? s_.height() : s_.width();
    const int m_lo = by_rows ? extent_lo.y() : extent_lo.x();
    const int m_hi = by_rows ? extent_hi.y() : extent_hi.x();
    const int pad = reach + 2 + (m_hi - m_lo) / 4;
    const int lo = std::max(0, m_lo - pad);
    const int hi = std::min(major_size - 1, m_hi + pad);
    Run chosen;
    Collect(fit.line, line_k, lo, hi, &b_.best_hits, &b_.best_band);
    bool ok = Choose(fit, b_.best_hits, &chosen);
    if (ok) {
      const auto major = [&](int j) {
        return by_rows ? b_.best_hits[j].v : b_.best_hits[j].u;
      };
      const int e0 = std::min(major(chosen.begin), major(chosen.end - 1));
      const int e1 = std::max(major(chosen.begin), major(chosen.end - 1));
      if ((lo > 0 && e0 - lo <= reach) ||
          (hi < major_size - 1 && hi - e1 <= reach)) {
        Collect(fit.line, line_k, 0, major_size - 1, &b_.best_hits,
                &b_.best_band);
        ok = Choose(fit, b_.best_hits, &chosen);
      }
    }
    if (!ok || chosen.own < options_.min_pixels) return false;
    best = chosen;
    const Hit& h0 = b_.best_hits[chosen.first_compatible];
    const Hit& h1 = b_.best_hits[chosen.last_compatible];
    // Centring fit: the run's own pixels and the band's along it.
    LineMoments moments(Eigen::Vector2d(h0.u, h0.v));
    for (int j = chosen.begin; j < chosen.end; ++j) {
      const Hit& h = b_.best_hits[j];
      if (h.own) moments.Add(h.u, h.v);
    }
    for (const Hit& h : b_.best_band) {
      if (h.own && h.t >= chosen.t_lo - 1.0f && h.t <= chosen.t_hi + 1.0f) {
        moments.Add(h.u, h.v);
      }
    }
    const LineMoments::Fit next = moments.Solve();
    if (!next.ok) return false;
    // Settled: the line moved so little over the run that recollecting
    // would find the same pixels.
    Eigen::Vector3d moved_line = next.line;
    if (moved_line.head<2>().dot(fit.line.head<2>()) < 0.0) {
      moved_line = -moved_line;
    }
    moved_line -= fit.line;
    const double moved =
        std::max(std::abs(moved_line.dot(Eigen::Vector3d(h0.u, h0.v, 1.0))),
                 std::abs(moved_line.dot(Eigen::Vector3d(h1.u, h1.v, 1.0))));
    fit = next;
    if (moved < kSettledPx) break;
    extent_lo = {std::min(h0.u, h1.u), std::min(h0.v, h1.v)};
    extent_hi = {std::max(h0.u, h1.u), std::max(h0.v, h1.v)};
  }
  // The line of the run's own pixels.
  const HitList& hits = b_.best_hits;
  fit = FitOwn(hits, best);
  if (!fit.ok) return false;

  // Orient the normal along the depth gradient (towards the far side).
  Eigen::Vector3d line = fit.line;
  const Eigen::Vector2d collected_along(-fit.line.y(), fit.line.x());
  if (!jumps_.direction.empty()) {
    double along = 0.0;
    const int stride = std::max(1, best.own / kOrientationSamples);
    int seen = 0;
    for (int j = best.begin; j < best.end; ++j) {
      if (!hits[j].own || seen++ % stride != 0) continue;
      const double d = jumps_.direction[hits[j].index];
      if (std::isfinite(d)) {
        along += std::cos(d) * line.x() + std::sin(d) * line.y();
      }
    }
    if (along < 0.0) line = -line;
  } else if (line.x() < 0.0 || (line.x() == 0.0 && line.y() < 0.0)) {
    line = -line;
  }
  const Eigen::Vector2d normal(line.x(), line.y());
  const Eigen::Vector2d along(-line.y(), line.x());
  const Eigen::Vector2d foot = -line.z() * normal;  // on the line
  const auto project = [&](const Hit& h) {
    return along.dot(Eigen::Vector2d(h.u, h.v));
  };
  const double ta = project(hits[best.first_compatible]);
  const double tb = project(hits[best.last_compatible]);
  const double t_start = std::min(ta, tb), t_end = std::max(ta, tb);
  if (t_end - t_start < options_.min_length_px) return false;

  out->line_uv = line;
  out->start_uv = foot + t_start * along;
  out->end_uv = foot + t_end * along;
  out->votes = s_.votes(cell);
  out->rms_px = fit.rms;
  out->face_label = 0;
  out->face_support = 0.0;
  // The pixels from start to end: in order to within a pixel along the
  // line they were collected on, which may run the other way.
  auto& ordered = b_.ordered;
  ordered.clear();
  for (int j = best.begin; j < best.end; ++j) {
    if (hits[j].own) {
      const Hit& h = hits[j];
      ordered.emplace_back(
          static_cast<float>(collected_along.dot(Eigen::Vector2d(h.u, h.v))),
          h.index);
    }
  }
  for (size_t i = 1; i < ordered.size(); ++i) {
    const auto item = ordered[i];
    size_t j = i;
    for (; j > 0 && ordered[j - 1] > item; --j) ordered[j] = ordered[j - 1];
    ordered[j] = item;
  }
  out->pixels.resize(ordered.size());
  for (size_t i = 0; i < ordered.size(); ++i) {
    out->pixels[i] = ordered[i].second;
  }
  if (line.x() != fit.line.x() || line.y() != fit.line.y()) {
    std::reverse(out->pixels.begin(), out->pixels.end());
  }
  return true;
}

// An accepted line's pixels, and the compatible jump pixels of its band
// along its extent, start no other line and stop voting.
void LineFinder::Claim(const JumpLine& line) {
  // The line's own pixels are the compatible ones of its run in best_hits.
  const Eigen::Vector2d along(-line.line_uv.y(), line.line_uv.x());
  const double t0 = along.dot(line.start_uv) - 1.0;
  const double t1 = along.dot(line.end_uv) + 1.0;
  // Inside its extent also the band's pixels of stray direction (within
  // two windows), clear of the ends where other lines meet it. The hits' t
  // runs along the unoriented refit line: project again.
  const double end_zone = 2.0 * options_.max_distance_px + 1.0;
  for (const Hit& hit : b_.best_hits) {
    const double t = along.dot(Eigen::Vector2d(hit.u, hit.v));
    if ((hit.compatible && t >= t0 && t <= t1) ||
        (hit.akin && t >= t0 + end_zone && t <= t1 - end_zone)) {
      s_.Claim(hit.index, hit.u, hit.v);
    }
  }
  for (const Hit& hit : b_.best_band) {
    const double t = along.dot(Eigen::Vector2d(hit.u, hit.v));
    if (hit.compatible && t >= t0 && t <= t1) s_.Claim(hit.index, hit.u, hit.v);
  }
  s_.UnvotePending();
}

void LineFinder::Extract(int cell, std::vector<JumpLine>* lines) {
  // Thesis table 3.3 again, on what stronger lines left.
  if (!s_.Passes(cell)) return;
  // And locally: more than votes_threshold of the cell's voters must lie
  // on one stretch of its line (their gaps at most max_gap_pixels + 2, as
  // voters are only the band's pixels in the cell's rho strip). Collect
  // only around such stretches.
  std::vector<float>& voters = b_.voters;
  s_.VoterPositions(cell, &voters);
  std::sort(voters.begin(), voters.end());
  const float voter_gap = static_cast<float>(options_.max_gap_pixels) + 2.0f;
  float t_lo = 0.0f, t_hi = -1.0f;  // the stretches' span
  for (size_t i = 0, j = 0; i < voters.size(); i = j) {
    for (j = i + 1; j < voters.size() && voters[j] - voters[j - 1] <= voter_gap;
         ++j) {
    }
    if (static_cast<int>(j - i) <= s_.votes_threshold()) continue;
    if (t_hi < t_lo) t_lo = voters[i];
    t_hi = voters[j - 1];
  }
  if (t_hi < t_lo) return;
  const double theta = s_.CellTheta(cell), rho = s_.CellRho(cell);
  const Eigen::Vector3d line(std::cos(theta), std::sin(theta), -rho);
  const bool by_rows = std::abs(line.x()) >= std::abs(line.y());
  // The major coordinate of the line's point at t: rho n + t (-sin, cos).
  const auto major = [&](double t) {
    return by_rows ? rho * line.y() + t * line.x()
                   : rho * line.x() - t * line.y();
  };
  const double margin = 2.0 * options_.max_gap_pixels + 4.0;
  const double m0 = major(t_lo), m1 = major(t_hi);
  Collect(line, s_.CellThetaIndex(cell), FloorInt(std::min(m0, m1) - margin),
          CeilInt(std::max(m0, m1) + margin), &b_.cell_hits, nullptr);
  b_.cell_runs = Split(b_.cell_hits);  // Refine splits again
  for (const Run& run : b_.cell_runs) {
    if (run.own < options_.min_pixels) continue;
    // Pixels taken by an earlier run of this cell no longer count.
    b_.run_hits.Assign(b_.cell_hits.begin() + run.begin,
                       b_.cell_hits.begin() + run.end);
    Run current = run;
    current.own = 0;
    for (Hit& hit : b_.run_hits) {
      hit.own = hit.own && !s_.claimed(hit.index);
      if (hit.own) ++current.own;
    }
    if (current.own < options_.min_pixels) continue;
    current.first_compatible -= run.begin;
    current.last_compatible -= run.begin;
    current.end -= run.begin;
    current.begin = 0;
    JumpLine found;
    if (!Refine(current, cell, &found)) continue;
    Claim(found);
    lines->push_back(std::move(found));
  }
}

}  // namespace rangebrep::lines_internal
