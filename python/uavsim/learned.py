"""The learned scheduler: a small network scoring every (UAV, tower) option, shared by training
(scripts/train-scheduler) and deployment (a `py:` policy file calling load_policy).

    from uavsim.learned import load_policy
    decide = load_policy("assets/schedulers/learned/weights.pt")
    matching = decide(state)          # [{"uav": id, "tower": id}, ...], always feasible

A decision has three parts, each a function here:

1. features(state): for every pair (UAV j, tower i) and for "stay" (j not scheduled), numbers
   computed from the state dict with docs/scheduler.md section 3's one-epoch prediction (the trip's
   times over the epoch, the energy the trip would leave against staying, feasibility) and section
   4's normalized reward (what uploading j's buffer at i alone adds to R_data and R_power), with
   each tower's share of the frames and how many UAVs could reach it.
2. Scorer: a per-pair network with rounds of context (what the other UAVs that can reach the
   tower and the other towers the UAV can reach look like), giving each UAV a logit per tower and
   one for staying.
3. decode(margin, feasible, panels): greedy by the margin of a pair over its UAV's "stay", taking a
   pair only when it is feasible, its UAV is not yet matched and its tower has a free panel
   (docs/scheduler.md section 2), and only while the margin is positive. It is the most likely
   outcome, step by step, of the process training samples: a pair at a time from a softmax over
   the pairs still open and "stop" (logit 0).

Everything is deterministic: the same state and weights give the same matching.
"""
import json

import numpy as np
import torch

# The one-step reward the features measure and the teacher optimizes: normalized, epsilon 0.5,
# the proposed policy's (docs/scheduler.md sections 4 and 5).
EPSILON = 0.5

PAIR_FEATURES = (
    "soc",                 # e_j / E_j
    "stay_soc",            # E'_j / E_j not scheduled
    "trip_soc",            # E'_j / E_j scheduled at tower i
    "trip_gain",           # trip_soc - stay_soc
    "go_fraction",         # t_go / u
    "back_fraction",       # t_back / u
    "charge_fraction",     # t_c / u
    "reserve_margin",      # (e_j - P_v t_go) / E_j - f_res: how far the trip is from the reserve bound
    "buffer_share",        # b_j / (sum of the towers' frames and the alive UAVs' buffers)
    "buffer_onboard",      # b_j / (sum of the alive UAVs' buffers)
    "tower_share",         # d_i / sum_i d_i (1 / N when no tower holds any)
    "tower_deficit",       # (mean_i d_i - d_i) / the same total as buffer_share
    "delta_data",          # M x (R_data with j's buffer at i - R_data with nobody scheduled)
    "delta_reward",        # M x the one-step reward's gain of scheduling j at i alone
    "inverse_panels",      # 1 / H_i
    "crowding",            # log(1 + UAVs that can reach i) - log(H_i)
    "rank_at_tower",       # fraction of i's other feasible UAVs gaining more reward there than j
    "rank_of_tower",       # fraction of j's other feasible towers where j gains more reward
    "uav_regret",          # M x (delta_reward - the best delta_reward of j at another tower)
    "tower_regret",        # M x (delta_reward - the best delta_reward of another UAV at i)
)

STAY_FEATURES = (
    "soc",
    "stay_soc",
    "flight_fraction",     # t_f / u, capped at 2
    "buffer_share",
    "buffer_onboard",
    "alive",
    "dies_staying",        # alive and E'_j = 0 if not scheduled
    "reachable_towers",    # feasible towers / N
    "best_gain",           # the largest trip_gain over j's feasible towers (0 when none)
    "best_delta_reward",   # the largest delta_reward over j's feasible towers (0 when none)
    "alive_fraction",      # alive UAVs / M
    "next_stay_soc",       # E'_j / E_j after staying this epoch and the next (to its first later waypoint)
    "frames_share",        # frames j is expected to capture this epoch / (all frames + all expected)
)

# A pair is offered only when it is feasible with this relative margin to spare (of the epoch for
# t_c, of the capacity for the reserve): the program's own check (docs/scheduler.md section 3)
# then accepts it whatever the last bit of a distance.
FEASIBILITY_SLACK = 1e-9

HIDDEN = 32   # width of every layer of the Scorer
ROUNDS = 2    # rounds of context


def _distance(a, b):
    """|a - b| over the last axis, summed x, y, z in that order as the scheduler does."""
    d = a - b
    return np.sqrt(d[..., 0] * d[..., 0] + d[..., 1] * d[..., 1] + d[..., 2] * d[..., 2])


def _data_reward(total_frames, square_sum, towers, all_frames):
    """docs/scheduler.md section 4's normalized R_data = J(d) sum d / all_frames, from sum d and
    sum d^2 over the towers (J = 1 when every tower holds none; R_data = 0 when no frame exists)."""
    jain = np.where(square_sum > 0, total_frames ** 2 / (towers * np.where(square_sum > 0, square_sum, 1.0)), 1.0)
    return jain * total_frames / all_frames if all_frames > 0 else np.zeros_like(jain * total_frames)


def _count_greater(values, axis):
    """For every entry, how many entries along `axis` are strictly greater."""
    moved = np.moveaxis(values, axis, -1)
    ordered = np.sort(moved, axis=-1)
    count = np.empty(moved.shape, dtype=np.int64)
    for k in np.ndindex(moved.shape[:-1]):
        count[k] = moved.shape[-1] - np.searchsorted(ordered[k], moved[k], side="right")
    return np.moveaxis(count, -1, axis)


def _regret(values, axis):
    """Each entry less the largest other entry along `axis` (-inf entries are absent; 0 where an
    entry has no other)."""
    ordered = np.sort(values, axis=axis)
    first = np.take(ordered, [-1], axis=axis)
    second = np.take(ordered, [-2], axis=axis) if values.shape[axis] > 1 else np.full_like(first, -np.inf)
    other = np.where(values == first, second, first)
    present = np.isfinite(values) & np.isfinite(other)
    return np.where(present, values - np.where(present, other, 0.0), 0.0)


def features(state):
    """The network's inputs for one state dict (docs/scheduler.md section 1.1).

    Returns a dict of numpy arrays: "pair" (M, N, len(PAIR_FEATURES)) float32, "stay"
    (M, len(STAY_FEATURES)) float32, "feasible" (M, N) bool (with FEASIBILITY_SLACK to spare),
    "panels" (N,) int64, and "uav_ids", "tower_ids" (M,), (N,) int64 in the state's order.
    Infeasible pairs' features are 0."""
    towers, uavs = state["towers"], state["uavs"]
    m, n = len(uavs), len(towers)
    u, v = float(state["epoch_s"]), float(state["cruise_speed_mps"])
    p_v, p_0 = float(state["power"]["cruise_w"]), float(state["power"]["hover_w"])
    f_res = float(state["reserve_fraction"])
    in_time = state.get("departure", "in_time") == "in_time"

    q = np.array([t["panel_xyz"] for t in towers], dtype=np.float64)
    panels = np.array([t["panels"] for t in towers], dtype=np.int64)
    d = np.array([t["data_frames"] for t in towers], dtype=np.float64)
    charge_w = np.array([t["tx_power_w"] * t["eta_t"] for t in towers], dtype=np.float64)
    p = np.array([a["xyz"] for a in uavs], dtype=np.float64)
    w = np.array([a["next_waypoint_xyz"] for a in uavs], dtype=np.float64)
    e = np.array([a["energy_j"] for a in uavs], dtype=np.float64)
    cap = np.array([a["capacity_j"] for a in uavs], dtype=np.float64)
    eta_u = np.array([a["eta_u"] for a in uavs], dtype=np.float64)
    alive = np.array([bool(a["alive"]) for a in uavs])
    b = np.where(alive, np.array([a["buffer_frames"] for a in uavs], dtype=np.float64), 0.0)

    # docs/scheduler.md section 3: the trip, feasibility and the energies
    t_go = _distance(q[None, :, :], p[:, None, :]) / v
    t_back = _distance(w[:, None, :], q[None, :, :]) / v if in_time else np.zeros((m, n))
    t_c = u - t_go - t_back
    after_go = e[:, None] - p_v * t_go
    feasible = (alive[:, None] & (t_c >= FEASIBILITY_SLACK * u)
                & (after_go >= (f_res + FEASIBILITY_SLACK) * cap[:, None]))
    on_panel = np.minimum(after_go + charge_w[None, :] * eta_u[:, None] * np.maximum(t_c, 0.0), cap[:, None])
    trip_soc = np.maximum(on_panel - p_v * t_back, 0.0) / cap[:, None]
    t_f = _distance(w, p) / v
    stay_soc = np.where(alive, np.maximum(e - p_v * t_f - p_0 * np.maximum(u - t_f, 0.0), 0.0), 0.0) / cap
    soc = e / cap
    later = np.array([a["later_waypoints_xyz"][0] if a.get("later_waypoints_xyz") else a["next_waypoint_xyz"]
                      for a in uavs], dtype=np.float64)
    t_next = _distance(later, w) / v
    next_stay_soc = np.maximum(stay_soc - (p_v * t_next + p_0 * np.maximum(u - t_next, 0.0)) / cap, 0.0)
    expected = np.array([a["expected_frames_per_epoch"][0] if a.get("expected_frames_per_epoch") else 0.0
                         for a in uavs], dtype=np.float64)

    # docs/scheduler.md section 4: the normalized reward's gain of each pair scheduled alone
    total = d.sum() + b.sum()
    base = _data_reward(d.sum(), (d * d).sum(), n, total)
    moved_sum = d.sum() + b[:, None]
    moved_squares = (d * d).sum() + 2.0 * b[:, None] * d[None, :] + (b * b)[:, None]
    delta_data = _data_reward(moved_sum, moved_squares, n, total) - base
    trip_gain = trip_soc - stay_soc[:, None]
    delta_reward = EPSILON * delta_data + (1.0 - EPSILON) * trip_gain / m

    buffer_share = b / total if total > 0 else np.zeros(m)
    onboard = b.sum()
    buffer_onboard = b / onboard if onboard > 0 else np.zeros(m)
    tower_share = d / d.sum() if d.sum() > 0 else np.full(n, 1.0 / n)
    tower_deficit = (d.mean() - d) / total if total > 0 else np.zeros(n)
    reach = feasible.sum(axis=0)
    crowding = np.log1p(reach) - np.log(panels)

    masked = np.where(feasible, delta_reward, -np.inf)
    rank_at_tower = _count_greater(masked, axis=0) / np.maximum(reach - 1, 1)[None, :]
    reach_of_uav = feasible.sum(axis=1)
    rank_of_tower = _count_greater(masked, axis=1) / np.maximum(reach_of_uav - 1, 1)[:, None]
    uav_regret = _regret(masked, axis=1)
    tower_regret = _regret(masked, axis=0)

    def grid(x):
        return np.broadcast_to(x, (m, n))

    pair = np.stack([
        grid(soc[:, None]), grid(stay_soc[:, None]), trip_soc, trip_gain, t_go / u, t_back / u, t_c / u,
        after_go / cap[:, None] - f_res, grid(buffer_share[:, None]), grid(buffer_onboard[:, None]),
        grid(tower_share[None, :]), grid(tower_deficit[None, :]), m * delta_data, m * delta_reward,
        grid(1.0 / panels[None, :]), grid(crowding[None, :]), rank_at_tower, rank_of_tower,
        m * uav_regret, m * tower_regret,
    ], axis=-1)
    pair = np.where(feasible[:, :, None], pair, 0.0)

    any_feasible = reach_of_uav > 0
    stay = np.stack([
        soc, stay_soc, np.minimum(t_f / u, 2.0), buffer_share, buffer_onboard, alive.astype(np.float64),
        (alive & (stay_soc <= 0.0)).astype(np.float64), reach_of_uav / n,
        np.where(any_feasible, np.where(feasible, trip_gain, -np.inf).max(axis=1, initial=-np.inf), 0.0),
        np.where(any_feasible, m * masked.max(axis=1, initial=-np.inf), 0.0),
        np.full(m, alive.mean()), next_stay_soc,
        np.where(alive, expected, 0.0) / max(total + np.where(alive, expected, 0.0).sum(), 1.0),
    ], axis=-1)
    return {
        "pair": pair.astype(np.float32), "stay": stay.astype(np.float32), "feasible": feasible,
        "panels": panels,
        "uav_ids": np.array([a["id"] for a in uavs], dtype=np.int64),
        "tower_ids": np.array([t["id"] for t in towers], dtype=np.int64),
    }


def _mlp(sizes):
    layers = []
    for k in range(len(sizes) - 1):
        layers.append(torch.nn.Linear(sizes[k], sizes[k + 1]))
        if k < len(sizes) - 2:
            layers.append(torch.nn.ReLU())
    return torch.nn.Sequential(*layers)


def _masked_pool(h, mask, dim):
    """Mean and max of h (..., M, N, H) over `dim` where mask (..., M, N) holds; 0 where none does."""
    m = mask.unsqueeze(-1).to(h.dtype)
    count = m.sum(dim=dim)
    mean = (h * m).sum(dim=dim) / count.clamp(min=1.0)
    peak = h.masked_fill(~mask.unsqueeze(-1), -1e9).amax(dim=dim)
    peak = torch.where(count > 0, peak, torch.zeros_like(peak))
    return torch.cat([mean, peak], dim=-1)


class _Context(torch.nn.Module):
    """One round of context: h + MLP([h, pool at the tower, pool of the UAV, the UAV's embedding]),
    its first layer split by input so that only the pair's own part runs on all M x N pairs."""

    def __init__(self, hidden):
        super().__init__()
        self.own = torch.nn.Linear(hidden, hidden)
        self.at_tower = torch.nn.Linear(2 * hidden, hidden, bias=False)
        self.of_uav = torch.nn.Linear(2 * hidden, hidden, bias=False)
        self.uav = torch.nn.Linear(hidden, hidden, bias=False)
        self.out = torch.nn.Linear(hidden, hidden)

    def forward(self, h, g, feasible):
        mixed = (self.own(h) + self.at_tower(_masked_pool(h, feasible, dim=-3)).unsqueeze(-3)
                 + (self.of_uav(_masked_pool(h, feasible, dim=-2)) + self.uav(g)).unsqueeze(-2))
        return h + self.out(torch.relu(mixed))


class Scorer(torch.nn.Module):
    """Logits (..., M, N + 1) for every UAV: one per tower (very negative where infeasible) and
    the last for staying on course. Inputs may carry leading batch axes.

    A pair's embedding starts as an MLP of its features; each of `rounds` rounds adds to it an MLP
    of its context (_Context): the masked mean and max of the embeddings of the feasible pairs at
    its tower (the competition for its panels) and of its UAV (its alternatives), and its UAV's
    embedding. Staying is scored from the UAV's embedding and the pool of its pairs."""

    def __init__(self, hidden=HIDDEN, rounds=ROUNDS):
        super().__init__()
        self.embed = _mlp([len(PAIR_FEATURES), hidden, hidden])
        self.embed_uav = _mlp([len(STAY_FEATURES), hidden, hidden])
        self.rounds = torch.nn.ModuleList(_Context(hidden) for _ in range(rounds))
        self.score = torch.nn.Linear(hidden, 1)
        self.score_stay = _mlp([3 * hidden, hidden, 1])

    def forward(self, pair, stay, feasible):
        h = self.embed(pair)
        g = self.embed_uav(stay)
        for context in self.rounds:
            h = context(h, g, feasible)
        towers = self.score(h).squeeze(-1).masked_fill(~feasible, -1e9)
        staying = self.score_stay(torch.cat([g, _masked_pool(h, feasible, dim=-2)], dim=-1))
        return torch.cat([towers, staying], dim=-1)


def decode(margin, feasible, panels):
    """The greedy matching of docs/scheduler.md section 2's constraints by margin.

    margin (M, N): a pair's score over its UAV's "stay"; feasible (M, N) bool; panels (N,) ints.
    Pairs are taken in decreasing margin (ties: lower UAV index, then lower tower index) while the
    margin is > 0, each only when feasible, its UAV unmatched and its tower with a free panel.
    Returns [(uav index, tower index), ...] sorted by UAV index."""
    margin = np.asarray(margin, dtype=np.float64)
    feasible = np.asarray(feasible, dtype=bool)
    free = np.array(panels, dtype=np.int64)
    js, is_ = np.nonzero(feasible & (margin > 0))
    order = np.lexsort((is_, js, -margin[js, is_]))
    matched = np.zeros(margin.shape[0], dtype=bool)
    chosen = []
    for k in order:
        j, i = js[k], is_[k]
        if not matched[j] and free[i] > 0:
            matched[j] = True
            free[i] -= 1
            chosen.append((int(j), int(i)))
    return sorted(chosen)


def tensors(feats):
    """A features() dict as the Scorer's inputs (unbatched torch tensors)."""
    return (torch.from_numpy(feats["pair"]), torch.from_numpy(feats["stay"]),
            torch.from_numpy(feats["feasible"]))


def margins(model, feats):
    """Each pair's logit over its UAV's stay logit, (M, N) float64 numpy."""
    with torch.no_grad():
        logits = model(*tensors(feats)).double().numpy()
    return logits[:, :-1] - logits[:, -1:]


def decide_with(model, state):
    """The model's matching for a state dict: [{"uav": id, "tower": id}, ...] by UAV id."""
    feats = features(state)
    pairs = decode(margins(model, feats), feats["feasible"], feats["panels"])
    matching = [{"uav": int(feats["uav_ids"][j]), "tower": int(feats["tower_ids"][i])} for j, i in pairs]
    return sorted(matching, key=lambda pair: pair["uav"])


def new_model(seed, hidden=HIDDEN, rounds=ROUNDS):
    """An untrained Scorer, its initial weights a function of the seed only."""
    generator_state = torch.random.get_rng_state()
    torch.manual_seed(seed)
    model = Scorer(hidden, rounds)
    torch.random.set_rng_state(generator_state)
    return model.eval()


def save(model, path, meta):
    """Writes the weights, what load_model needs to rebuild the model and `meta` (JSON-able: what
    trained it), the last two as JSON text (torch.load's weights_only reads no floats)."""
    config = {"hidden": model.score.in_features, "rounds": len(model.rounds),
              "pair_features": list(PAIR_FEATURES), "stay_features": list(STAY_FEATURES), "epsilon": EPSILON}
    torch.save({"config": json.dumps(config), "meta": json.dumps(meta, sort_keys=True),
                "state_dict": model.state_dict()}, path)


def load_model(weights_path):
    """The Scorer saved at weights_path; refuses weights made for other features."""
    saved = torch.load(weights_path, map_location="cpu", weights_only=True)
    config = json.loads(saved["config"])
    if config["pair_features"] != list(PAIR_FEATURES) or config["stay_features"] != list(STAY_FEATURES):
        raise ValueError(f"{weights_path}: weights for other features than uavsim.learned computes; "
                         "train again (scripts/train-scheduler)")
    model = Scorer(int(config["hidden"]), int(config["rounds"]))
    model.load_state_dict(saved["state_dict"])
    return model.eval()


def load_policy(weights_path):
    """decide(state) -> matching for the weights at weights_path: the `py:` policy's function."""
    torch.set_num_threads(1)
    model = load_model(weights_path)

    def decide(state):
        return decide_with(model, state)

    return decide


def action(feats, pairs):
    """A SchedulingEnv action ((M,) tower index per UAV index, -1 to stay) for decoded pairs."""
    act = np.full(len(feats["uav_ids"]), -1, dtype=np.int64)
    for j, i in pairs:
        act[j] = i
    return act

