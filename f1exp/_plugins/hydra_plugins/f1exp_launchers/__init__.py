"""f1exp's Hydra launcher plugins. Hydra loads launchers only from its `hydra_plugins`
namespace, so they live here: on sys.path through the editable install's dev-mode-dirs, and as
`hydra_plugins/f1exp_launchers` in the wheel (pyproject.toml)."""
