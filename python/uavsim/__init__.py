"""uavsim from Python: the simulator of infrastructure-assisted multi-UAV surveillance networks.

    import uavsim
    sim = uavsim.Simulation("paper", overrides={"fleet.altitude_m": 120.0}, seed=1)
    sim.run_epoch()
    sim.uavs()["soc"]                 # numpy arrays, one row a UAV
    uavsim.decide(sim.state(), "proposed")

docs/python.md describes every call.
"""
from ._uavsim import Simulation, decide
from . import env

__all__ = ["Simulation", "decide", "env"]
