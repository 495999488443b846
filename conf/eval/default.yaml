# Evaluation episodes (f1exp-eval, and periodic evaluation during training).
episodes: 3
laps: 2                  # an episode ends after this many laps, a collision, or the time limit
# s, or auto: laps x the track's length / min_mean_speed, so that the laps asked for fit on any
# track (Spa, the longest real circuit at 551 m: 1102 s for 2 laps; the default random track's
# 80 m lap: 80 s, more than a 60 s training episode). An episode the limit cuts short of its
# laps is a warning and counted (summary time_limited).
time_limit: auto
min_mean_speed: 1.0      # m/s: twice the slowest command (env.action.v_min): a driver slower than
                         # this over the laps asked for is crawling, not worth waiting for
start:                   # on the centerline at s = 0 facing along it
  mode: fixed
  s: 0.0
  lateral: 0.0
num_envs: 1              # > 1: episodes run side by side in this many envs (episode k runs
                         # with seed + k, env and policy, as in the sequential run)
workers: none            # none: those envs in this process; process: one worker process each
render_png: true         # top-down trajectory picture per episode
objective: progress      # what f1exp-eval returns to a sweeper: progress | lap_time (trainer.objective)
# Videos (f1exp/evaluation/video.py, frames by f1exp/sim/frames.py; the same frame as the env's
# render() in rgb_array mode). With eval.num_envs=1 only: frames come from the env in this process.
video: false             # an MP4 and a GIF of every episode in the run folder (or video_dir)
video_dir: null          # null: the run folder (the leaderboard's: leaderboard.out)
video_name: "{track}_{episode}"  # file name without suffix: {track} name, {episode} from 0
video_view: follow       # follow: a window that moves with the car | track: the whole track
video_window: 20.0       # m across the follow view's width (the height by the frame's aspect)
video_width: 640         # px, even (H.264's 4:2:0 colour)
video_height: 480        # px, even
video_margin_px: 10      # px of border around the track in the track view
video_fps: 25            # frames per second of simulated time: a frame every round(control rate
                         # / fps) control steps (25 Hz control: 25 -> every step), played in real time
video_quality: 5         # H.264 quality on imageio's 1 (smallest) .. 10 (best) scale: crf 25
video_preset: veryfast   # libx264's speed/size trade-off: ultrafast .. slow (experiments/bench_video.py)
video_rays: 20           # every n-th LiDAR beam drawn as a ray (0: hits only)
video_font_px: 18        # px: the height of the text (lap, lap time, last lap, speed)
gif: true                # also a GIF (smaller, for a README) beside each MP4
gif_fps: 10              # GIF frames per second: every round(video fps / gif_fps)-th video frame
                         # (25 fps: every 2nd, played at 12.5 fps); browsers play at most 50
gif_scale: 0.5           # GIF size as a fraction of the video's
gif_max_seconds: 30.0    # s of the episode in the GIF, from its start (a README picture, not a race)
