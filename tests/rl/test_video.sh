#!/usr/bin/env bash
# Videos: `mdpo eval --video` writes a 50-frame H.264 MP4 of every task that ffprobe reads with
# the right frame count, size and rate (Gym's 1/dt); --gif and --frame too; `mdpo train
# --capture-video` leaves eval.csv and progress.csv identical to a run without it (wall-clock
# columns aside) and writes one video per evaluation; bad video flags, a missing ffmpeg and a
# missing GL driver (glvnd pointed at no EGL vendor) are one-line errors.
set -euo pipefail
mdpo=$1
work=$2
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }

declare -A fps=([Walker2d-v4]=125 [Hopper-v4]=125 [HalfCheetah-v4]=20 [Ant-v4]=20 [Humanoid-v4]=67
  [Swimmer-v4]=25 [InvertedPendulum-v4]=25 [InvertedDoublePendulum-v4]=20 [Reacher-v4]=50)
for env in "${!fps[@]}"; do
  "$mdpo" train --env "$env" --algo sac --total-timesteps 1 --learning-starts 1 --eval-freq 1 \
    --eval-episodes 1 --buffer-size 100 --batch-size 1 --hidden 8,8 --run-dir "$work/$env" \
    > /dev/null 2>&1 || fail "$env: training a one-step run"
  "$mdpo" eval "$work/$env" --episodes 20 --video "$work/$env.mp4" --video-length 50 \
    --width 160 --height 120 > "$work/$env.log" 2>&1 || fail "$env: $(tail -1 "$work/$env.log")"
  got=$(ffprobe -v error -count_frames -select_streams v:0 -show_entries \
    stream=codec_name,width,height,nb_read_frames,avg_frame_rate -of csv=p=0 "$work/$env.mp4")
  [[ $got == "h264,160,120,${fps[$env]}/1,50" ]] || fail "$env: ffprobe says [$got]"
done

run=$work/Walker2d-v4
"$mdpo" eval "$run" --episodes 1 --gif "$work/w.gif" --frame "$work/w.png" --video-length 30 \
  > /dev/null
[[ $(ffprobe -v error -show_entries stream=codec_name -of csv=p=0 "$work/w.gif") == gif ]] || fail "gif"
[[ $(ffprobe -v error -show_entries stream=codec_name,width -of csv=p=0 "$work/w.png") == png,480 ]] ||
  fail "png"

# --capture-video changes no number of the run.
args=(--env InvertedPendulum-v4 --algo mdpo-auto --total-timesteps 1200 --learning-starts 400
  --eval-freq 400 --eval-episodes 2 --checkpoint-freq 400 --hidden 16,16)
"$mdpo" train "${args[@]}" --run-dir "$work/plain" > /dev/null 2>&1
"$mdpo" train "${args[@]}" --run-dir "$work/video" --capture-video > /dev/null 2>&1
cmp -s "$work/plain/eval.csv" "$work/video/eval.csv" || fail "eval.csv differs with --capture-video"
cols=$(head -1 "$work/plain/progress.csv" | tr ',' '\n' | grep -nvE '^(steps_per_second|time_s)$' |
  cut -d: -f1 | paste -sd,)
cmp -s <(cut -d, -f"$cols" "$work/plain/progress.csv") <(cut -d, -f"$cols" "$work/video/progress.csv") ||
  fail "progress.csv differs with --capture-video"
[[ $(ls "$work/video/videos") == $'step_1200.mp4\nstep_400.mp4\nstep_800.mp4' ]] ||
  fail "videos: $(ls "$work/video/videos" | paste -sd' ')"

# One line, non-zero exit status, no file left.
expect() {  # status, message start, command...
  local want=$1 msg=$2
  shift 2
  set +e
  out=$("$@" 2>&1 >/dev/null)
  status=$?
  set -e
  [[ $status == "$want" && $out == "$msg"* && $(wc -l <<< "$out") -eq 1 ]] ||
    fail "$* gave $status [$out], expected $want [$msg...]"
}
expect 2 "mdpo: --video $work/x.avi: expected a .mp4 file" "$mdpo" eval "$run" --video "$work/x.avi"
expect 2 "mdpo: --gif $work/x.mp4: expected a .gif file" "$mdpo" eval "$run" --gif "$work/x.mp4"
expect 2 "mdpo: --width, --height, --camera, --video-length: need --video" "$mdpo" eval "$run" --width 64
expect 2 "mdpo: Walker2d-v4 has no camera 'top' (it has: track)" "$mdpo" eval "$run" --video \
  "$work/x.mp4" --camera top
expect 1 "mdpo: video: ffmpeg not found; install it" env PATH=/nonexistent "$mdpo" eval "$run" \
  --video "$work/x.mp4"
expect 1 "mdpo: render: no EGL display (Mesa's surfaceless platform); install Mesa's EGL" \
  env __EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent "$mdpo" eval "$run" --video "$work/x.mp4"
expect 1 "mdpo: video: ffmpeg not found; install it" env PATH=/nonexistent "$mdpo" train \
  "${args[@]}" --run-dir "$work/no_ffmpeg" --capture-video  # at the start, not at an evaluation
[[ ! -e $work/x.mp4 && ! -e $work/no_ffmpeg/progress.csv && -z $(ls "$work" | grep tmp || true) ]] ||
  fail "a failed video left files"
echo "video: 9 tasks x 50 frames, gif, png; --capture-video changes nothing; errors are one line"
