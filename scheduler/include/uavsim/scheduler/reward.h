// The one-step reward R = eps R_data + (1 - eps) R_power of a predicted epoch (docs/scheduler.md
// section 4; paper §III-C-4; the paper's minus sign between the terms is a typo, its objective
// (eq. 4) adds).
//
//   kPaper:       R_data = sum_i d'_i / (sigma(d') + sigma_0), sigma the population standard
//                 deviation of the tower frames, sigma_0 = 1 frame (the printed form divides by
//                 zero when the towers hold equal data); R_power = sum_j E'_j / E_j.
//   kNormalized:  R_data = J(d') sum_i d'_i / (sum_i d'_i + sum_j b'_j), J the Jain index
//                 (sum d)^2 / (N sum d^2), taken as 1, and the ratio as 0, when there is no data;
//                 R_power = mean over all UAVs (dead ones count 0) of E'_j / E_j. Both terms lie
//                 in [0, 1].
#pragma once

#include <span>
#include <string>
#include <vector>

#include "uavsim/scheduler/prediction.h"
#include "uavsim/scheduler/state.h"

namespace uavsim::scheduler {

enum class RewardKind { kPaper, kNormalized };

/// "paper" or "normalized": the name scenarios, the command line and run records use.
std::string RewardName(RewardKind kind);
/// Every reward's name, the default ("normalized") first.
std::vector<std::string> RewardNames();
/// The reward named `name`; throws std::invalid_argument naming the allowed names otherwise.
RewardKind RewardFromName(const std::string& name);

/// sigma_0 of the paper reward [frames]: keeps R_data finite when every tower holds the same data.
inline constexpr double kPaperSigma0Frames = 1.0;

struct RewardTerms {
  double reward = 0;   ///< eps r_data + (1 - eps) r_power
  double r_data = 0;   ///< R_data
  double r_power = 0;  ///< R_power
};

/// Jain's fairness index (sum x)^2 / (n sum x^2) of `values`, in [1/n, 1]; 1 when all are 0.
double JainIndex(std::span<const double> values);

/// R_data of tower frames d'. `total_frames` = sum_i d'_i + sum_j b'_j (the normalized form's
/// denominator; the paper form ignores it).
double DataReward(RewardKind kind, std::span<const double> tower_frames, double total_frames);

/// The reward of `prediction` (of `state`) with weight `epsilon` in [0, 1] on R_data.
RewardTerms Reward(const State& state, const Prediction& prediction, double epsilon,
                   RewardKind kind);

}  // namespace uavsim::scheduler
