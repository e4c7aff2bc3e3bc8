"""SUMO backend: libsumo (default) or traci. The only package that imports SUMO."""

from sumo_env.backends.sumo.backend import SumoBackend
from sumo_env.backends.sumo.network import RoundaboutNetwork

__all__ = ["RoundaboutNetwork", "SumoBackend"]
