"""What the tests of the Python module check the scheduler's arrays against, written out from
docs/scheduler.md rather than taken from the module."""
import numpy as np


def feasibility(state):
    """Section 3's feasibility of every (UAV, tower) pair of a state dict, as a bool array: alive,
    t_c = u - t_go - t_back >= 0, and e_j - P_v t_go >= f_res E_j."""
    v, u, p_v = state["cruise_speed_mps"], state["epoch_s"], state["power"]["cruise_w"]
    mask = np.zeros((len(state["uavs"]), len(state["towers"])), dtype=bool)
    for j, uav in enumerate(state["uavs"]):
        for i, tower in enumerate(state["towers"]):
            q = np.array(tower["panel_xyz"])
            t_go = np.linalg.norm(q - np.array(uav["xyz"])) / v
            t_back = np.linalg.norm(np.array(uav["next_waypoint_xyz"]) - q) / v
            mask[j, i] = (uav["alive"] and u - t_go - t_back >= 0
                          and uav["energy_j"] - p_v * t_go >= state["reserve_fraction"] * uav["capacity_j"])
    return mask
