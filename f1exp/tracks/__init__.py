"""Race tracks: the Track type, procedural generators and the CSV loader (Hydra `_target_`s)."""

from f1exp.tracks.circuit_generator import random_circuit
from f1exp.tracks.circuits import load_circuit
from f1exp.tracks.csv_loader import load_csv
from f1exp.tracks.errors import TrackError
from f1exp.tracks.procedural import oval, random_track
from f1exp.tracks.raceline import Raceline, read_raceline
from f1exp.tracks.track import Track

__all__ = [
    "Raceline",
    "Track",
    "TrackError",
    "load_circuit",
    "load_csv",
    "oval",
    "random_circuit",
    "random_track",
    "read_raceline",
]
