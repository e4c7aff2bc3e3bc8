"""Errors raised for bad input. Each carries a one-line message saying what and where."""

from __future__ import annotations


class SumoEnvError(ValueError):
    """Base class: bad input to the toolkit (never a bug inside it)."""


class ConfigError(SumoEnvError):
    """An unknown option, or an option with a value out of range."""


class ScenarioError(SumoEnvError):
    """A scenario that cannot be found, parsed or driven (no roundabout, unreachable exit...)."""


class EntryBlocked(ScenarioError):
    """The ego could not enter the network: its entry stayed blocked by traffic (a demand the road cannot carry).
    Not the driver's doing: an unseeded reset draws another start, an evaluation records the episode as blocked."""


class ActionError(SumoEnvError):
    """An action that is not a finite vector of the action space's shape."""


class UsageError(SumoEnvError):
    """The env used out of order: a step before reset or after the episode ended, anything after close()."""
