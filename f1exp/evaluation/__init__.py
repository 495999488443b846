"""Evaluation: episodes in one env or a vector env, the one episode record, summaries."""

from f1exp.evaluation.episodes import run_episode, run_vector_episodes
from f1exp.evaluation.harness import evaluation_config, run_episodes
from f1exp.evaluation.record import EpisodeResult, episode_record, summarize

__all__ = [
    "EpisodeResult",
    "episode_record",
    "evaluation_config",
    "run_episode",
    "run_episodes",
    "run_vector_episodes",
    "summarize",
]
