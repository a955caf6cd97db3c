#include "uavsim/scheduler/reward.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "epsilon_check.h"
#include "field_error.h"

namespace uavsim::scheduler {

void CheckEpsilon(double epsilon) {
  if (!(epsilon >= 0.0 && epsilon <= 1.0)) {
    throw std::invalid_argument("epsilon = " + NumberText(epsilon) + ": must be in [0, 1]");
  }
}

std::string RewardName(RewardKind kind) { return kind == RewardKind::kPaper ? "paper" : "normalized"; }

std::vector<std::string> RewardNames() {
  return {RewardName(RewardKind::kNormalized), RewardName(RewardKind::kPaper)};
}

RewardKind RewardFromName(const std::string& name) {
  for (RewardKind kind : {RewardKind::kNormalized, RewardKind::kPaper}) {
    if (name == RewardName(kind)) return kind;
  }
  throw std::invalid_argument("reward '" + name + "' is not allowed; allowed: " + AllowedText(RewardNames()));
}

double JainIndex(std::span<const double> values) {
  double sum = 0.0;
  double sum_sq = 0.0;
  for (double x : values) {
    sum += x;
    sum_sq += x * x;
  }
  if (sum_sq == 0.0) return 1.0;
  return sum * sum / (static_cast<double>(values.size()) * sum_sq);
}

double DataReward(RewardKind kind, std::span<const double> tower_frames, double total_frames) {
  double sum = 0.0;
  for (double d : tower_frames) sum += d;
  if (kind == RewardKind::kNormalized) {
    if (!(total_frames > 0.0)) return 0.0;  // no data anywhere yet: J = 1, ratio 0
    return JainIndex(tower_frames) * sum / total_frames;
  }
  // Two passes for the deviation: sum d^2 / N - mean^2 cancels badly when the towers are close.
  const double n = static_cast<double>(tower_frames.size());
  const double mean = sum / n;
  double squares = 0.0;
  for (double d : tower_frames) squares += (d - mean) * (d - mean);
  return sum / (std::sqrt(squares / n) + kPaperSigma0Frames);
}

RewardTerms Reward(const State& state, const Prediction& prediction, double epsilon,
                   RewardKind kind) {
  CheckEpsilon(epsilon);
  if (prediction.energy_j.size() != state.uavs.size() ||
      prediction.buffer_frames.size() != state.uavs.size() ||
      prediction.tower_frames.size() != state.towers.size()) {
    throw std::invalid_argument("Reward: the prediction is not of this state's size");
  }
  double total_frames = 0.0;
  for (double d : prediction.tower_frames) total_frames += d;
  for (double b : prediction.buffer_frames) total_frames += b;
  double soc_sum = 0.0;
  for (std::size_t j = 0; j < state.uavs.size(); ++j) {
    soc_sum += prediction.energy_j[j] / state.uavs[j].capacity_j;
  }
  RewardTerms terms;
  terms.r_data = DataReward(kind, prediction.tower_frames, total_frames);
  terms.r_power =
      kind == RewardKind::kNormalized ? soc_sum / static_cast<double>(state.uavs.size()) : soc_sum;
  terms.reward = epsilon * terms.r_data + (1.0 - epsilon) * terms.r_power;
  return terms;
}

}  // namespace uavsim::scheduler
