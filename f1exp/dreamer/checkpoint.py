"""The checkpoint file format moved to f1exp/checkpoint.py (every learner writes it); this name
stays for the commands and imports that used it:

    uv run python -m f1exp.dreamer.checkpoint --weights-only RUN/checkpoint.pt agent.pt
"""

from f1exp.checkpoint import (  # noqa: F401 - re-exported for older imports
    FORMAT,
    CheckpointError,
    convert_trusted,
    export_weights,
    load_checkpoint,
    main,
    save_checkpoint,
    saved_config,
    upgrade_config,
)

if __name__ == "__main__":
    main()
