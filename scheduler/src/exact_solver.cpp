// Exact one-step optimum by branch and bound. docs/scheduler.md derives the bounds.
//
// Depth d decides candidate order_[d] (largest buffer first): not scheduled, or one of its
// feasible towers with a free panel. With k = min(free panels, candidates left), at most k of the
// remaining candidates charge; a node's upper bound is the smaller of
//   (1) split:  data_weight * DataBound + soc_weight * (soc so far + idle soc of the rest)
//               + PricedGains::GainsBound  (the soc gains of at most k charging candidates);
//   (2) joint:  data_weight * per_frame * S + soc_weight * (soc so far + idle soc of the rest)
//               + PricedGains::JointBound  (gains plus frames at per_frame each),
// where DataBound maximizes R_data over a water-filling relaxation of where the remaining frames
// can go, and per_frame bounds R_data / S over the same relaxation (J / T, or
// 1 / (sigma + sigma_0)); R_data <= per_frame * S turns (2) into a bound that is a sum over the
// candidates that charge, so it sees the competition for panels between frames and energy.
// Children are searched best bound first and cut when their bound cannot beat the incumbent (the
// count-th best so far) by more than kPruneSlack. A node limit may stop the search early: it then
// returns its best so far and the largest bound of what it left unexplored (docs/scheduler.md
// section 11).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <queue>
#include <stdexcept>
#include <string>
#include <vector>

#include "field_error.h"
#include "matching_problem.h"
#include "time_budget.h"
#include "uavsim/scheduler/solvers.h"

namespace uavsim::scheduler {
namespace {

// A subtree is cut when its bound exceeds the incumbent by less than this, relative. It absorbs
// the rounding of the bounds (a few ulp, 1e-16 relative each) so that rounding can never cut the
// optimum, at the price of calling a matching within 1e-14 of the optimum optimal.
constexpr double kPruneSlack = 1e-14;
// The paper form's bound lowers the relaxed variance by this, relative to the mean square, before
// the square root: var = Q / N - S^2 / N^2 cancels, and a lower bound of sigma must stay one.
constexpr double kVarianceSafety = 1e-12;

constexpr double kMinusInfinity = -std::numeric_limits<double>::infinity();

// Sums of the k largest of `values[from..]` for k = 0..size - from, for every `from`. The suffix
// is kept sorted (largest first) by inserting one value per step, O(n^2) in all: at 1000
// candidates a sort per suffix would cost more than the search's whole time budget
// (docs/scheduler.md section 11).
std::vector<std::vector<double>> SuffixTopSums(const std::vector<double>& values) {
  const std::size_t n = values.size();
  std::vector<std::vector<double>> table(n + 1);
  std::vector<double> rest;  // values[from..], largest first
  rest.reserve(n);
  for (std::size_t from = n + 1; from-- > 0;) {
    if (from < n) {
      rest.insert(std::upper_bound(rest.begin(), rest.end(), values[from], std::greater<>()),
                  values[from]);
    }
    table[from].reserve(rest.size() + 1);
    table[from].assign(1, 0.0);
    for (double v : rest) table[from].push_back(table[from].back() + v);
  }
  return table;
}

// Coordinate-descent sweeps for the panel prices. Any prices >= 0 give a valid bound; these only
// tighten it (on the benchmark states the bound stops improving after about 10 sweeps).
constexpr int kPriceSweeps = 20;

// Bounds on what the remaining candidates can add through their matching, at most k of them
// matched (k = min(free panels, candidates left)), with the panel limits relaxed by prices
// p_i >= 0 (a Lagrangian relaxation; any prices give a valid bound, good ones a tight one):
//   gains:  sum_i p_i free_i + the k largest over the candidates left of max(0, best_r)
//   joint:  sum_i p_i free_i + the k largest of max(0, slope b_r + best_r)
// with best_r = max over r's feasible towers of (soc_weight * soc gain at i - p_i): the first
// bounds the soc gains, the second the soc gains plus the frames valued at `slope` each (an upper
// bound of R_data per frame). With all prices 0, "each candidate's best tower". Otherwise the
// prices minimize the root's bound for the weights soc gain + price_slope b_r by coordinate
// descent: given the others, the best p_i is the (H_i + 1)-th largest margin of tower i over each
// candidate's next best choice, as in an auction.
class PricedGains {
 public:
  PricedGains(const MatchingProblem& problem, const std::vector<int>& order, bool priced,
              double price_slope)
      : price_(problem.towers(), 0.0), best_(order.size()), buffer_(order.size()) {
    const int n = problem.towers();
    const auto feasible = [&](int r, int i) {
      return problem.pair_soc[static_cast<std::size_t>(r) * n + i] != MatchingProblem::kInfeasible;
    };
    const auto gain = [&](int r, int i) {
      return problem.soc_weight *
             (problem.pair_soc[static_cast<std::size_t>(r) * n + i] - problem.idle_soc[r]);
    };
    if (priced) TunePrices(problem, price_slope);
    std::vector<double> surplus(order.size());
    for (std::size_t d = 0; d < order.size(); ++d) {
      const int r = order[d];
      best_[d] = -std::numeric_limits<double>::infinity();
      for (int i = 0; i < n; ++i) {
        if (feasible(r, i)) best_[d] = std::max(best_[d], gain(r, i) - price_[i]);
      }
      buffer_[d] = problem.buffer[r];
      surplus[d] = std::max(best_[d], 0.0);
    }
    top_gains_ = SuffixTopSums(surplus);
  }

  double GainsBound(int depth, int k, const std::vector<int>& free_panels) const {
    return PanelValue(free_panels) + top_gains_[depth][k];
  }

  double JointBound(int depth, int k, const std::vector<int>& free_panels, double slope,
                    std::vector<double>& scratch) const {
    scratch.clear();
    for (std::size_t d = depth; d < best_.size(); ++d) {
      scratch.push_back(std::max(slope * buffer_[d] + best_[d], 0.0));
    }
    std::nth_element(scratch.begin(), scratch.begin() + k, scratch.end(), std::greater<>());
    double total = PanelValue(free_panels);
    for (int m = 0; m < k; ++m) total += scratch[m];
    return total;
  }

 private:
  // Candidate r's two best choices by weight - price over its feasible towers: the best (and its
  // tower) and the best at any other tower (and that tower); -infinity when there is none.
  struct TopTwo {
    double best = kMinusInfinity;
    int best_tower = -1;
    double second = kMinusInfinity;
    int second_tower = -1;

    void Offer(double value, int tower) {
      if (value > best) {
        second = best;
        second_tower = best_tower;
        best = value;
        best_tower = tower;
      } else if (value > second) {
        second = value;
        second_tower = tower;
      }
    }
  };

  // Coordinate descent on the prices for the weights soc gain + price_slope b_r. Tower i's best
  // price given the others needs, per candidate that may charge there, its best choice elsewhere
  // (max(0, the best weight - price at another tower)); each candidate's two best choices are
  // kept and rescanned only when a price among them changes, so a sweep costs about the number
  // of feasible pairs instead of candidates x towers^2 (docs/scheduler.md section 11). The
  // maxima are the same whatever the order they are taken in, so the prices are too.
  void TunePrices(const MatchingProblem& problem, double price_slope) {
    const int n = problem.towers();
    const int c = problem.candidates();
    std::vector<double> weight(static_cast<std::size_t>(c) * n, 0.0);
    std::vector<std::vector<int>> at_tower(n);  // candidates that may charge at each tower
    for (int r = 0; r < c; ++r) {
      for (int k = problem.option_begin[r]; k < problem.option_begin[r + 1]; ++k) {
        const int i = problem.options[k];
        const std::size_t pair = static_cast<std::size_t>(r) * n + i;
        weight[pair] = problem.soc_weight * (problem.pair_soc[pair] - problem.idle_soc[r]) +
                       price_slope * problem.buffer[r];
        at_tower[i].push_back(r);
      }
    }
    std::vector<TopTwo> top(c);
    const auto rescan = [&](int r) {
      top[r] = TopTwo{};
      for (int k = problem.option_begin[r]; k < problem.option_begin[r + 1]; ++k) {
        const int i = problem.options[k];
        top[r].Offer(weight[static_cast<std::size_t>(r) * n + i] - price_[i], i);
      }
    };
    for (int r = 0; r < c; ++r) rescan(r);
    std::vector<double> margins;
    // A sweep that changes no price leaves the next ones nothing to do: stop there.
    bool changed = true;
    for (int sweep = 0; sweep < kPriceSweeps && changed; ++sweep) {
      changed = false;
      for (int i = 0; i < n; ++i) {
        margins.clear();
        for (int r : at_tower[i]) {
          const double elsewhere = top[r].best_tower != i ? top[r].best : top[r].second;
          const double other = std::max(0.0, elsewhere);
          const double margin = weight[static_cast<std::size_t>(r) * n + i] - other;
          if (margin > 0.0) margins.push_back(margin);
        }
        const std::size_t panels = problem.panels[i];
        const double old_price = price_[i];
        if (margins.size() <= panels) {
          price_[i] = 0.0;
        } else {
          std::nth_element(margins.begin(), margins.begin() + static_cast<std::ptrdiff_t>(panels),
                           margins.end(), std::greater<>());
          price_[i] = margins[panels];
        }
        if (price_[i] == old_price) continue;
        changed = true;
        for (int r : at_tower[i]) {
          if (top[r].best_tower == i || top[r].second_tower == i) {
            rescan(r);
          } else {
            top[r].Offer(weight[static_cast<std::size_t>(r) * n + i] - price_[i], i);
          }
        }
      }
    }
  }

  double PanelValue(const std::vector<int>& free_panels) const {
    double value = 0.0;
    for (std::size_t i = 0; i < price_.size(); ++i) value += price_[i] * free_panels[i];
    return value;
  }

  std::vector<double> price_;                   // p_i per tower
  std::vector<double> best_;                    // best_r by depth
  std::vector<double> buffer_;                  // b_r by depth
  std::vector<std::vector<double>> top_gains_;  // [depth][k]
};

// DataBound's result: the largest R_data over the relaxation, and the largest R_data per frame
// delivered in all (J / T for the normalized form, 1 / (sigma + sigma_0) for the paper's).
struct DataLimits {
  double value = 0.0;
  double per_frame = 0.0;
};

// Candidates by buffer, largest first, ties by optimistic value then index: the large buffers
// shape R_data most, and deciding them first tightens the data bound soonest (on 12 random
// 20 x 10 states this order needs 2 to 4 times fewer nodes than by optimistic value).
std::vector<int> CandidatesByBuffer(const MatchingProblem& problem) {
  std::vector<int> order = problem.CandidatesByValue();
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return problem.buffer[a] > problem.buffer[b]; });
  return order;
}

struct Incumbent {
  double value = kMinusInfinity;
  std::vector<int> tower_of;  // per candidate
};

// What BranchAndBound::Run found.
struct SearchResult {
  std::vector<Incumbent> best;  // best first
  bool complete = false;        // the search finished: `best` is proven
  double upper_bound = 0.0;     // when not complete: a proven bound on the best objective
  std::int64_t nodes = 0;       // node evaluations spent
};

struct WorseFirst {
  bool operator()(const Incumbent& a, const Incumbent& b) const { return a.value > b.value; }
};

class BranchAndBound {
 public:
  BranchAndBound(const MatchingProblem& problem, int count)
      : p_(problem),
        count_(count),
        order_(CandidatesByBuffer(problem)),
        frames_(problem.tower_frames),
        free_(problem.panels),
        tower_of_(problem.candidates(), -1),
        children_(problem.candidates()) {
    const int c = p_.candidates();
    std::vector<double> buffers(c);
    idle_suffix_.assign(c + 1, 0.0);
    for (int d = c - 1; d >= 0; --d) {
      const int r = order_[d];
      buffers[d] = p_.buffer[r];
      idle_suffix_[d] = idle_suffix_[d + 1] + p_.idle_soc[r];
    }
    top_buffer_ = SuffixTopSums(buffers);
    // Prices: none; tuned to the soc gains; tuned to the gains plus the frames at their largest
    // worth (R_data <= data_scale * S).
    gains_.emplace_back(p_, order_, false, 0.0);
    gains_.emplace_back(p_, order_, true, 0.0);
    gains_.emplace_back(p_, order_, true, p_.data_weight * p_.data_scale());
    BuildTowerCaps();
    for (int f : free_) free_total_ += f;
    for (double d : frames_) {
      sum_ += d;
      sum_sq_ += d * d;
    }
    lowest_.reserve(frames_.size());
    filling_.reserve(frames_.size());
  }

  // A known matching to start from (an incumbent for count 1).
  void Seed(const std::vector<int>& tower_of) { Offer(EvaluateMatching(p_, tower_of), tower_of); }

  // Searches with at most `max_nodes` node evaluations (the root's bound, every child's bound,
  // every leaf's objective). Complete: the best matchings, proven. Stopped by the limit: the best
  // found so far and a proven bound on the best objective: the largest of the best found and the
  // bounds of everything not explored yet (the node the search stopped in and, at each depth
  // above it, the first child not yet searched: children are searched in decreasing bound
  // order), raised by the pruning slack, since a pruned subtree may hold that much more than the
  // best found and the bounds round by as much.
  SearchResult Run(std::int64_t max_nodes) {
    max_nodes_ = max_nodes;
    SearchResult result;
    if (Spend()) result.complete = Branch(0, Bound(0, kMinusInfinity));
    while (!best_.empty()) {
      result.best.push_back(best_.top());
      best_.pop();
    }
    std::reverse(result.best.begin(), result.best.end());
    result.nodes = nodes_;
    if (!result.complete) {
      double bound = unexplored_;
      if (!result.best.empty()) bound = std::max(bound, result.best.front().value);
      result.upper_bound = bound + kPruneSlack * std::abs(bound);
    }
    return result;
  }

 private:
  struct Child {
    double bound = 0.0;
    int tower = -1;  // -1: not scheduled
  };

  // tower_caps_[(depth * N + i) * (max_panels_ + 1) + k]: the sum of the k largest buffers of the
  // candidates order_[depth..] that may charge at tower i, k = 0..H_i: the most frames tower i can
  // still receive with k free panels. Built from the last depth up, keeping each tower's H_i
  // largest feasible buffers so far (largest first): O(candidates x towers x panels).
  void BuildTowerCaps() {
    const int c = p_.candidates();
    const int n = p_.towers();
    max_panels_ = *std::max_element(p_.panels.begin(), p_.panels.end());
    tower_caps_.assign(static_cast<std::size_t>(c + 1) * n * (max_panels_ + 1), 0.0);
    std::vector<std::vector<double>> largest(n);  // per tower, at most H_i buffers, largest first
    for (int depth = c - 1; depth >= 0; --depth) {
      const int r = order_[depth];
      for (int k = p_.option_begin[r]; k < p_.option_begin[r + 1]; ++k) {
        std::vector<double>& top = largest[p_.options[k]];
        const auto at = std::upper_bound(top.begin(), top.end(), p_.buffer[r], std::greater<>());
        if (at - top.begin() < p_.panels[p_.options[k]]) {
          top.insert(at, p_.buffer[r]);
          if (static_cast<int>(top.size()) > p_.panels[p_.options[k]]) top.pop_back();
        }
      }
      for (int i = 0; i < n; ++i) {
        const std::vector<double>& top = largest[i];
        double* caps = &tower_caps_[(static_cast<std::size_t>(depth) * n + i) * (max_panels_ + 1)];
        for (int k = 1; k <= p_.panels[i]; ++k) {
          caps[k] = caps[k - 1] + (k <= static_cast<int>(top.size()) ? top[k - 1] : 0.0);
        }
      }
    }
  }

  double TowerCap(int depth, int tower) const {
    return tower_caps_[(static_cast<std::size_t>(depth) * p_.towers() + tower) * (max_panels_ + 1) +
                       free_[tower]];
  }

  double Threshold() const {
    if (static_cast<int>(best_.size()) < count_) return kMinusInfinity;
    const double worst = best_.top().value;
    return worst + kPruneSlack * std::abs(worst);
  }

  void Offer(double value, const std::vector<int>& tower_of) {
    if (static_cast<int>(best_.size()) < count_) {
      best_.push({value, tower_of});
    } else if (value > Threshold()) {
      best_.pop();
      best_.push({value, tower_of});
    }
  }

  void Assign(int r, int tower) {
    tower_of_[r] = tower;
    if (tower < 0) {
      soc_ += p_.idle_soc[r];
      return;
    }
    const double b = p_.buffer[r];
    soc_ += p_.pair_soc[static_cast<std::size_t>(r) * p_.towers() + tower];
    sum_sq_ += (2.0 * frames_[tower] + b) * b;
    frames_[tower] += b;
    sum_ += b;
    --free_[tower];
    --free_total_;
  }

  // One node evaluation of the work limit; false when it is spent.
  bool Spend() {
    if (nodes_ >= max_nodes_) return false;
    ++nodes_;
    return true;
  }

  // Searches the node of candidates order_[0..depth) decided, whose upper bound is `bound`.
  // Returns false when the work limit stopped it, after adding the bounds of what it did not
  // explore to unexplored_; the search's state is restored either way.
  bool Branch(int depth, double bound) {
    const int r = order_[depth];
    const bool last = depth + 1 == p_.candidates();
    std::vector<Child>& children = children_[depth];
    children.clear();
    // Assign is undone by restoring what it changed, not by subtracting: no rounding drift.
    const double saved_sum = sum_;
    const double saved_sum_sq = sum_sq_;
    const double saved_soc = soc_;
    const auto restore = [&](int tower, double saved_frames) {
      tower_of_[r] = -1;
      sum_ = saved_sum;
      sum_sq_ = saved_sum_sq;
      soc_ = saved_soc;
      if (tower < 0) return;
      frames_[tower] = saved_frames;
      ++free_[tower];
      ++free_total_;
    };
    // -1 (not scheduled) first, then the feasible towers by index: ties keep this order.
    for (int k = p_.option_begin[r] - 1; k < p_.option_begin[r + 1]; ++k) {
      const int tower = k < p_.option_begin[r] ? -1 : p_.options[k];
      if (tower >= 0 && free_[tower] == 0) continue;
      if (!Spend()) {
        // Stopped in this node: part of its children are evaluated, none searched.
        unexplored_ = std::max(unexplored_, bound);
        return false;
      }
      const double saved_frames = tower >= 0 ? frames_[tower] : 0.0;
      Assign(r, tower);
      if (last) {
        Offer(p_.Objective(frames_, soc_), tower_of_);
      } else {
        children.push_back({Bound(depth + 1, Threshold()), tower});
      }
      restore(tower, saved_frames);
    }
    if (last) return true;
    std::stable_sort(children.begin(), children.end(),
                     [](const Child& a, const Child& b) { return a.bound > b.bound; });
    for (std::size_t next = 0; next < children.size(); ++next) {
      const Child& child = children[next];
      if (child.bound <= Threshold()) break;  // sorted: the rest cannot do better
      const double saved_frames = child.tower >= 0 ? frames_[child.tower] : 0.0;
      Assign(r, child.tower);
      const bool complete = Branch(depth + 1, child.bound);
      restore(child.tower, saved_frames);
      if (!complete) {
        // Sorted: the next child bounds every one not searched yet.
        if (next + 1 < children.size()) {
          unexplored_ = std::max(unexplored_, children[next + 1].bound);
        }
        return false;
      }
    }
    return true;
  }

  // Upper bound of the objective over every completion of candidates order_[0..depth), the
  // smaller of (1) and (2) of the file comment; (2) only when (1) does not reach `threshold`.
  double Bound(int depth, double threshold) {
    const int left = p_.candidates() - depth;
    const int k = std::min(free_total_, left);
    const double soc_base = p_.soc_weight * (p_.fixed_soc + soc_ + idle_suffix_[depth]);
    double gains = std::numeric_limits<double>::infinity();
    for (const PricedGains& g : gains_) gains = std::min(gains, g.GainsBound(depth, k, free_));
    if (p_.data_weight == 0.0) return soc_base + gains;
    const DataLimits data = DataBound(depth, top_buffer_[depth][k]);
    const double split = p_.data_weight * data.value + soc_base + gains;
    if (split <= threshold || k == 0) return split;
    const double slope = p_.data_weight * data.per_frame;
    double joint = std::numeric_limits<double>::infinity();
    for (const PricedGains& g : gains_) {
      joint = std::min(joint, g.JointBound(depth, k, free_, slope, joint_scratch_));
    }
    return std::min(split, slope * sum_ + soc_base + joint);
  }

  // Largest R_data over a water-filling relaxation of where the remaining frames can go. Frames
  // are poured into the free towers lowest level first (for a given total, the least sum of
  // squares), under three valid limits: at most `extra` frames in all; tower i at most
  // TowerCap(depth, i); and the towers below any level together at most the largest buffers left
  // that their free panels can take (top_buffer_ of their panel count), since each UAV charges at
  // one tower only. When that last limit binds, the towers below freeze and pouring moves on to
  // the higher ones. The sweep evaluates R_data's bound on every piece of constant filling set.
  DataLimits DataBound(int depth, double extra) {
    // R = 0 is in the relaxation: R_data as it stands, computed as the leaves compute it.
    DataLimits best = Current();
    if (!(extra > 0.0)) return best;
    lowest_.clear();
    for (int i = 0; i < p_.towers(); ++i) {
      if (free_[i] > 0 && TowerCap(depth, i) > 0.0) lowest_.push_back(i);
    }
    std::sort(lowest_.begin(), lowest_.end(),
              [&](int a, int b) { return frames_[a] < frames_[b]; });
    const int towers = static_cast<int>(lowest_.size());
    const int left = p_.candidates() - depth;
    filling_.clear();        // towers rising with the level
    int started = 0;         // towers of lowest_ reached by the level
    int started_panels = 0;  // their free panels
    double poured = 0.0;     // R, frames added so far
    double done = 0.0;       // frames added to the towers that stopped (full or frozen)
    double done_sq = 0.0;    // their increase of Q
    double rising = 0.0;     // sum of the start frames of the filling towers
    double rising_sq = 0.0;  // and of their squares
    double level = towers > 0 ? frames_[lowest_.front()] : 0.0;
    while (true) {
      while (started < towers && frames_[lowest_[started]] <= level) {
        const int i = lowest_[started++];
        started_panels += free_[i];
        filling_.push_back(i);
        rising += frames_[i];
        rising_sq += frames_[i] * frames_[i];
      }
      const int t = static_cast<int>(filling_.size());
      if (t == 0) {
        if (started == towers) return best;
        level = frames_[lowest_[started]];
        continue;
      }
      // The level rises until the next tower starts, a filling one is full, `extra` is poured,
      // or the towers reached so far hold all the frames their panels can take.
      double to =
          started < towers ? frames_[lowest_[started]] : std::numeric_limits<double>::infinity();
      for (int i : filling_) to = std::min(to, frames_[i] + TowerCap(depth, i));
      const double below_limit = top_buffer_[depth][std::min(started_panels, left)];
      const double budget = std::min(extra, below_limit) - poured;
      const bool stops = level + budget / t <= to;
      if (stops) to = level + std::max(budget, 0.0) / t;
      const DataLimits piece =
          PieceBound(t, sum_ - rising + done, sum_sq_ - rising_sq + done_sq, level, to);
      best.value = std::max(best.value, piece.value);
      best.per_frame = std::max(best.per_frame, piece.per_frame);
      poured += t * (to - level);
      level = to;
      if (stops) {
        if (extra <= below_limit) return best;  // all of `extra` is poured
        // The towers reached so far are full together: they freeze at this level.
        done += t * level - rising;
        done_sq += t * level * level - rising_sq;
        rising = 0.0;
        rising_sq = 0.0;
        filling_.clear();
        continue;
      }
      for (std::size_t k = 0; k < filling_.size();) {
        const int i = filling_[k];
        const double cap = TowerCap(depth, i);
        if (frames_[i] + cap > level) {
          ++k;
          continue;
        }
        done += cap;
        done_sq += (2.0 * frames_[i] + cap) * cap;
        rising -= frames_[i];
        rising_sq -= frames_[i] * frames_[i];
        filling_[k] = filling_.back();
        filling_.pop_back();
      }
    }
  }

  // DataLimits of the towers' frames as they stand.
  DataLimits Current() const {
    const double value = DataReward(p_.kind, frames_, p_.total_frames);
    if (p_.kind == RewardKind::kNormalized) {
      return {value, p_.total_frames > 0.0 ? JainIndex(frames_) / p_.total_frames : 0.0};
    }
    // value = S / (sigma + sigma_0); with no frames sigma = 0.
    return {value, sum_ > 0.0 ? value / sum_ : 1.0 / kPaperSigma0Frames};
  }

  // DataLimits along one piece of the sweep: t towers at the level x in [lo, hi], the others'
  // sums a and c, so S = a + t x and Q = c + t x^2.
  DataLimits PieceBound(int t, double a, double c, double lo, double hi) const {
    const double n = static_cast<double>(p_.towers());
    if (p_.kind == RewardKind::kNormalized) {
      // R_data = S^3 / (N Q T): stationary where t x^2 - 2 a x + 3 c = 0. J / T = S^2 / (N Q T):
      // stationary at x = c / a.
      const double total = p_.total_frames;
      const auto data = [&](double x) {
        const double s = a + t * x;
        const double q = c + t * x * x;
        return q > 0.0 ? s * s * s / (n * q * total) : 0.0;
      };
      const auto per_frame = [&](double x) {
        const double s = a + t * x;
        const double q = c + t * x * x;
        return q > 0.0 ? s * s / (n * q * total) : 1.0 / total;
      };
      DataLimits best{std::max(data(lo), data(hi)), std::max(per_frame(lo), per_frame(hi))};
      const double disc = a * a - 3.0 * t * c;
      if (disc >= 0.0) {
        for (double root : {(a - std::sqrt(disc)) / t, (a + std::sqrt(disc)) / t}) {
          if (root > lo && root < hi) best.value = std::max(best.value, data(root));
        }
      }
      if (a > 0.0 && c / a > lo && c / a < hi) {
        best.per_frame = std::max(best.per_frame, per_frame(c / a));
      }
      return best;
    }
    // Paper form: S grows along the piece and sigma is at least its least value there; the
    // variance (c + t x^2) / N - (a + t x)^2 / N^2 is a convex quadratic, least at x = a / (N - t).
    const double x = t < p_.towers() ? std::clamp(a / (n - t), lo, hi) : lo;
    const double mean_sq = (c + t * x * x) / n;
    const double mean = (a + t * x) / n;
    const double variance = mean_sq - mean * mean - kVarianceSafety * mean_sq;
    const double per_frame = 1.0 / (std::sqrt(std::max(variance, 0.0)) + kPaperSigma0Frames);
    return {(a + t * hi) * per_frame, per_frame};
  }

  const MatchingProblem& p_;
  const int count_;
  const std::vector<int> order_;  // candidate decided at each depth
  std::vector<double> idle_suffix_;
  std::vector<std::vector<double>> top_buffer_;  // [depth][k], frames
  std::vector<PricedGains> gains_;               // three price sets
  std::vector<double> joint_scratch_;            // PricedGains::JointBound's

  std::vector<double> frames_;  // d'_i with the decided candidates
  std::vector<int> free_;       // free panels per tower
  int free_total_ = 0;
  std::vector<int> tower_of_;                 // per candidate; -1 for undecided or idle
  double sum_ = 0.0;                          // S
  double sum_sq_ = 0.0;                       // Q
  double soc_ = 0.0;                          // soc total of the decided candidates
  std::vector<std::vector<Child>> children_;  // per depth, reused
  std::vector<double> tower_caps_;
  int max_panels_ = 0;
  std::vector<int> lowest_;   // DataBound's scratch: free towers, lowest first
  std::vector<int> filling_;  // DataBound's scratch: towers rising with the level
  std::priority_queue<Incumbent, std::vector<Incumbent>, WorseFirst> best_;
  std::int64_t max_nodes_ = 0;
  std::int64_t nodes_ = 0;
  double unexplored_ = kMinusInfinity;  // largest bound of what a stopped search left
};

void CheckNodeLimit(const char* solver, std::int64_t max_nodes) {
  if (max_nodes < 1) {
    throw std::invalid_argument(std::string(solver) + ": max_nodes = " + std::to_string(max_nodes) +
                                ": must be >= 1");
  }
}

// The cost model of NodeLimit (docs/scheduler.md section 11): the worst CPU time measured on the
// development machine (2-core AMD EPYC, shared) over random paper-like states from 10 x 5 to
// 1000 x 100 with 1-5 panels, both rewards and eps 0, 0.5 and 1, times a margin. A search's fixed
// part (problem, large-fleet seed, the search's tables, the decision) grows as M^2 (the
// suffix tables) and M N (the pairs); a node's cost as N (the data bound's water filling) and
// M N (the joint bound and the per-tower tables it reads).
constexpr double kSetupFixedS = 50e-6;
constexpr double kSetupPerUavSquaredS = 3.5e-8;
constexpr double kSetupPerPairS = 6.5e-7;
constexpr double kSetupMargin = 2.0;
constexpr double kNodeFixedS = 0.3e-6;
constexpr double kNodePerTowerS = 0.061e-6;
constexpr double kNodePerPairS = 1.29e-10;
constexpr double kNodeMargin = 1.5;
// Share of the budget the model may plan to spend: the rest is the margin for a slower or busier
// machine than the one the model was measured on.
constexpr double kBudgetShare = 0.3;

}  // namespace

void CheckTimeBudget(double time_budget_s) {
  if (!(time_budget_s > 0.0) || !std::isfinite(time_budget_s)) {
    throw std::invalid_argument("time budget = " + NumberText(time_budget_s) +
                                " s: must be a finite number of seconds > 0");
  }
}

double SearchSetupSeconds(const State& state) {
  const double uavs = static_cast<double>(state.uavs.size());
  const double pairs = uavs * static_cast<double>(state.towers.size());
  return kSetupMargin *
         (kSetupFixedS + kSetupPerUavSquaredS * uavs * uavs + kSetupPerPairS * pairs);
}

std::int64_t NodeLimit(const State& state, double time_budget_s, int solves) {
  CheckTimeBudget(time_budget_s);
  if (solves < 1) {
    throw std::invalid_argument("NodeLimit: solves = " + std::to_string(solves) + ": must be >= 1");
  }
  const double towers = static_cast<double>(state.towers.size());
  const double pairs = static_cast<double>(state.uavs.size()) * towers;
  const double node_s =
      kNodeMargin * (kNodeFixedS + kNodePerTowerS * towers + kNodePerPairS * pairs);
  const double search_s = kBudgetShare * time_budget_s / solves - SearchSetupSeconds(state);
  const double nodes = std::floor(search_s / node_s);
  if (!(nodes >= 1.0)) return 1;
  // Beyond 2^62 nodes (a budget of centuries) the limit cannot bind anyway.
  return nodes >= 0x1p62 ? kUnlimitedNodes : static_cast<std::int64_t>(nodes);
}

Decision SolveExact(const State& state, double epsilon, RewardKind kind, std::int64_t max_nodes) {
  CheckNodeLimit("SolveExact", max_nodes);
  const MatchingProblem problem = BuildMatchingProblem(state, epsilon, kind);
  if (problem.candidates() == 0) {
    Decision empty = MakeDecision(state, problem, {});
    SetProof(empty, "exact", empty.reward, 0);
    return empty;
  }
  BranchAndBound search(problem, 1);
  search.Seed(LocalSearchMatching(problem));
  const SearchResult result = search.Run(max_nodes);
  Decision best = MakeDecision(state, problem, result.best.front().tower_of);
  if (result.complete) {
    SetProof(best, "exact", best.reward, result.nodes);
  } else {
    SetProof(best, "anytime", result.upper_bound, result.nodes);
  }
  return best;
}

std::vector<Decision> SolveTopMatchings(const State& state, double epsilon, RewardKind kind,
                                        int count, std::int64_t max_nodes) {
  if (count < 1) {
    throw std::invalid_argument("SolveTopMatchings: count = " + std::to_string(count) +
                                ": must be >= 1");
  }
  CheckNodeLimit("SolveTopMatchings", max_nodes);
  const MatchingProblem problem = BuildMatchingProblem(state, epsilon, kind);
  if (problem.candidates() == 0) {
    Decision empty = MakeDecision(state, problem, {});
    SetProof(empty, "exact", empty.reward, 0);
    return {empty};
  }
  BranchAndBound search(problem, count);
  SearchResult result = search.Run(max_nodes);
  if (!result.complete) {
    // Stopped, perhaps before any leaf: the large-fleet matching joins what was found (it cannot
    // be seeded as SolveExact's is: the search would find it again and list it twice).
    std::vector<int> seed = LocalSearchMatching(problem);
    const bool found = std::any_of(result.best.begin(), result.best.end(),
                                   [&](const Incumbent& b) { return b.tower_of == seed; });
    if (!found) {
      const double value = EvaluateMatching(problem, seed);
      const auto at = std::find_if(result.best.begin(), result.best.end(),
                                   [&](const Incumbent& b) { return b.value < value; });
      result.best.insert(at, {value, std::move(seed)});
      if (static_cast<int>(result.best.size()) > count) result.best.pop_back();
    }
  }
  std::vector<Decision> decisions;
  for (const Incumbent& found : result.best) {
    decisions.push_back(MakeDecision(state, problem, found.tower_of));
  }
  double upper_bound = result.complete ? decisions.front().reward : result.upper_bound;
  for (const Decision& d : decisions) upper_bound = std::max(upper_bound, d.reward);
  for (Decision& d : decisions) {
    SetProof(d, result.complete ? "exact" : "anytime", upper_bound, result.nodes);
  }
  return decisions;
}

}  // namespace uavsim::scheduler
