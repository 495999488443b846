# TensorBoard event files under <run dir>/tb
dir: tb
flush_secs: 10
