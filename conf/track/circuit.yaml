# A real circuit by name: track=circuit track.name=Spielberg (the CSV loader of conf/track/csv.yaml
# on <folder>/<name>_centerline.csv, with its raceline when <name>_raceline.csv is there).
# List them: uv run python -m f1exp.tracks.list_circuits
defaults:
  - csv          # every loader setting of track=csv (smoothing, raceline, geometry)
  - _self_

_target_: f1exp.tracks.load_circuit
name: ???        # e.g. Spielberg, Monza, Oschersleben (the file stem before _centerline.csv)
# The f1tenth_racetracks folder: $F1EXP_TRACKS when set, else ../shared/tracks/f1tenth_racetracks
# beside the checkout. A relative path is taken from the directory Hydra was started in.
folder: ${oc.env:F1EXP_TRACKS,${f1exp_repo:}/../shared/tracks/f1tenth_racetracks}
path: ${.folder}/${.name}_centerline.csv   # the file loaded, derived (use track=csv for others)
