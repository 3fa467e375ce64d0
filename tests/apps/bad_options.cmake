# Every option of every app, given a bad value: the app must exit 1, name the option in its
# message and write nothing (issue 13: apps validate everything before they start). Each case
# is "app|option named in the message|arguments...", '|'-separated; with -DQUICK=ON (the
# sanitizer presets) only the cases starting with '*' run. An app whose binary was not
# built (APPS lacks it) is skipped with its cases; the data-dependent defaults are off
# (ACT_MOCAP_DIR unset), so nothing here needs the CMU clips.
#   cmake "-DAPPS=act_sim=/path/act_sim|act_mocap=..." -DWORK=dir -P bad_options.cmake
cmake_minimum_required(VERSION 3.25)
string(REPLACE "|" ";" APPS "${APPS}")
unset(ENV{ACT_MOCAP_DIR})
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
set(OUT ${WORK}/out)        # given as --out to every run: must never be created
set(NODIR ${WORK}/no/such)  # a directory that does not exist
file(WRITE ${WORK}/file.txt "not a directory\n")
set(cases
  # act_sim: the inputs issue 13 lists, then every other option
  "*act_sim|--lag|--lag|nan"
  "*act_sim|--duration|--duration|-1"
  "*act_sim|--duration|--duration|nan"
  "*act_sim|--fov|--fov|nan"
  "*act_sim|--fov|--fov|0"
  "*act_sim|--fov|--fov|200"
  "*act_sim|--drop-frames|--drop-frames|1.5"
  "*act_sim|--drop-joints|--drop-joints|nan"
  "*act_sim|--stereo-mount-pitch|--stereo-mount-pitch|nan"
  "*act_sim|--seed|--seed|-1"
  "*act_sim|--refiner|--refiner|foo"
  "*act_sim|--timing|--timing|foo"
  "*act_sim|--fallback|--fallback|foo"
  "*act_sim|--side|--side|foo"
  "*act_sim|--voter-mode|--voter-mode|foo"
  "*act_sim|--end|--end|foo"
  "*act_sim|--end|--end|brake"
  "*act_sim|--rate|--rate|1e6"
  "*act_sim|--start-height|--start-height|-5"
  "*act_sim|--video-width|--video|--video-width|0"
  "*act_sim|--clip|--clip|${NODIR}/x.amc"
  "act_sim|--clip|--clip|synthetic:runner"
  "act_sim|--clips|--clips|${NODIR}"
  "act_sim|--clips|--clips|${WORK}"
  "act_sim|--set|--set|slowish"
  "act_sim|--set|--set|slow"
  "act_sim|--systems|--systems|act,foo"
  "act_sim|--systems|--systems|act,act"
  "act_sim|--out|--out|${WORK}/file.txt/x"
  "act_sim|--video|--video=maybe"
  "act_sim|--no-plots|--no-plots=maybe"
  "act_sim|--quiet|--quiet=maybe"
  "act_sim|--gimbal-pan|--gimbal-pan=maybe"
  "act_sim|--replan-from-reference|--replan-from-reference=maybe"
  "act_sim|--start-distance|--start-distance|0"
  "act_sim|--start-distance|--start-distance|0.5|--start-height|0"
  "act_sim|--start-bearing|--start-bearing|inf"
  "act_sim|--substeps|--substeps|0"
  "act_sim|--substeps|--substeps|2.5"
  "act_sim|--perception|--perception|lidar"
  "act_sim|--detector-pixel-sigma|--perception|rendered|--detector-pixel-sigma|-1"
  "act_sim|--detector-miss|--perception|rendered|--detector-miss|1.5"
  "act_sim|--occluded|--perception|rendered|--occluded|hidden"
  "act_sim|--render-supersample|--perception|rendered|--render-supersample|0"
  "act_sim|--render-supersample|--perception|rendered|--render-supersample|8"
  "act_sim|--model|--perception|rendered|--model|${NODIR}/pose.onnx"
  "act_sim|--model|--perception|rendered|--model|${WORK}/file.txt"
  "act_sim|--model|--perception|stereo|--model|${WORK}/file.txt"
  "act_sim|--config|--perception|rendered|--config|${WORK}/file.txt"
  "act_sim|--layout|--perception|rendered|--layout|body25"
  "act_sim|--stereo-pixel-sigma|--stereo-pixel-sigma|-1"
  "act_sim|--stereo-disparity-sigma|--stereo-disparity-sigma|nan"
  "act_sim|--stereo-outliers|--stereo-outliers|2"
  "act_sim|--stereo-drop|--stereo-drop|-0.1"
  "act_sim|--poison-joints|--poison-joints|1.01"
  "act_sim|--seed|--seed|1e3"
  "act_sim|--window|--window|0"
  "act_sim|--window|-N|40"
  "act_sim|--order|--order|-1"
  "act_sim|--order|--order|15"
  "act_sim|--order|--order|6|--window|5"
  "act_sim|--weight|--weight|-1"
  "act_sim|--voter-threshold|--voter-threshold|0"
  "act_sim|--r0|--r0|nan"
  "act_sim|--r0|--r0|1"
  "act_sim|--k|--k|-0.1"
  "act_sim|--gate|--gate|0.5"
  "act_sim|--pitch-min|--pitch-min|-95"
  "act_sim|--pitch-max|--pitch-max|45"
  "act_sim|--pitch-min|--pitch-min|10|--pitch-max|0"
  "act_sim|--min-height|--min-height|-1"
  "act_sim|--replan-held|--replan-held|maybe"
  "act_sim|--retreat|--retreat|maybe"
  "act_sim|--escape|--escape|2"
  "act_sim|--heading|--heading|north"
  "act_sim|--heading|--heading|face-subject|--timing|minimal"
  "act_sim|--escape-horizon|--escape-horizon|0"
  "act_sim|--escape-margin|--escape-margin|-1"
  "act_sim|--vmax|--vmax|0"
  "act_sim|--amax|--amax|inf"
  "act_sim|--max-yaw-rate|--max-yaw-rate|0"
  "act_sim|--stretch|--stretch|1"
  "act_sim|--retries|--retries|-1"
  "act_sim|--safety-radius|--safety-radius|-2"
  "act_sim|--yaw-timing|--yaw-timing|sometimes"
  "act_sim|--yaw-timing|--yaw-timing|own|--end|natural"
  # act_sim with a partner (issue 14)
  "act_sim|--systems act-group|--systems|act-group"
  "act_sim|--partner|--clip|synthetic:walker|--clip|synthetic:dancer|--partner|synthetic:dancer"
  "act_sim|--partner|--clip|synthetic:walker|--partner|synthetic:dancer|--perception|rendered"
  "act_sim|--group-margin|--clip|synthetic:walker|--partner|synthetic:dancer|--group-margin|0.95"
  "act_sim|--group-switch|--clip|synthetic:walker|--partner|synthetic:dancer|--group-switch|0.5"
  "act_sim|--partner-offset|--clip|synthetic:walker|--partner|synthetic:dancer|--partner-offset|nan,0"
  "act_sim|--group-view|--group-view|sideways"
  "act_sim|--planning-mode|--planning-mode|best"
  "act_sim|--ideas|--ideas|arrival,teleport"
  "act_sim|--arrival-horizon|--arrival-horizon|0"
  "act_sim|--gate-release|--gate-release|0.5"
  "act_sim|--gate-release|--planning-mode|reachable|--gate-release|1.2"
  "act_sim|--carrot-distance|--carrot-distance|0"
  "act_sim|--step-angle|--step-angle|0"
  "act_sim|--near-margin|--near-margin|-1"
  "act_sim|--commit-follow|--commit-follow|90"
  "act_sim|--commit-margin|--commit-margin|1"
  "act_sim|--window-tau|--window-tau|0"
  "act_sim|--elevation-step|--elevation-step|0"
  # act_mocap
  "*act_mocap|--clip|${NODIR}/x.bvh"
  "act_mocap|--clip|--clip|synthetic:"
  "act_mocap|--asf|--asf|${NODIR}/x.asf"
  "act_mocap|--amc-rate|--amc-rate|0"
  "act_mocap|--amc-rate|--amc-rate|1e6"
  "act_mocap|--csv|--csv|${NODIR}/x.csv"
  "act_mocap|--csv|--csv|${WORK}"
  "act_mocap|--rate|--rate|nan"
  "act_mocap|--frame-data|--frame-data|${NODIR}/x.dat"
  "act_mocap|--at|--at|-1"
  # act_refine_eval
  "*act_refine_eval|--clips|--clips|${NODIR}"
  "act_refine_eval|--out|--out|${WORK}/file.txt/x"
  "act_refine_eval|--rate|--rate|0"
  "act_refine_eval|--seconds|--seconds|nan"
  "act_refine_eval|--windows|--windows|5,x"
  "act_refine_eval|--orders|--orders|1,9"
  "act_refine_eval|--weights|--weights|1,-1"
  "act_refine_eval|--ours-window|--ours-window|99"
  "act_refine_eval|--ours-order|--ours-order|-3"
  "act_refine_eval|--ours-order|--ours-order|7|--ours-window|5"
  "act_refine_eval|--ours-weight|--ours-weight|inf"
  "act_refine_eval|--kalman-q|--kalman-q|0"
  "act_refine_eval|--kalman-sigma|--kalman-sigma|nan"
  "act_refine_eval|--distance|--distance|0"
  "act_refine_eval|--outlier-probability|--outlier-probability|2"
  "act_refine_eval|--drop-probability|--drop-probability|-1"
  # viewpoint_eval
  "*viewpoint_eval|--clips|--clips|${NODIR}"
  "viewpoint_eval|--out|--out|${WORK}/file.txt/x"
  "viewpoint_eval|--rate|--rate|1e6"
  "viewpoint_eval|--weight|--weight|-1"
  "viewpoint_eval|--hfov|--hfov|180"
  # planning_compare
  "*planning_compare|--cases|--cases|0"
  "planning_compare|--cases|--cases|1e9"
  "planning_compare|--seed|--seed|-1"
  "planning_compare|--detours|--detours|-1"
  # act_calibrate (every case with a valid --list and --out ${OUT}, which must not appear)
  "*act_calibrate|--board|--list|${WORK}/file.txt|--out|${OUT}|--board|9x1"
  "act_calibrate|--board|--list|${WORK}/file.txt|--out|${OUT}|--board|nine"
  "act_calibrate|--board|--list|${WORK}/file.txt|--out|${OUT}|--board|9x6x2"
  "act_calibrate|--list|--list|${NODIR}/stereo_calib.xml|--out|${OUT}"
  "act_calibrate|--list|--out|${OUT}"
  "act_calibrate|--out|--list|${WORK}/file.txt|--out|${NODIR}/calib.yml"
  "act_calibrate|--out|--list|${WORK}/file.txt"
  "act_calibrate|--square|--list|${WORK}/file.txt|--out|${OUT}|--square|0"
  "act_calibrate|--square|--list|${WORK}/file.txt|--out|${OUT}|--square|nan"
  "act_calibrate|--summary|--list|${WORK}/file.txt|--out|${OUT}|--summary|${NODIR}/calib.json"
  "act_calibrate|--min-pairs|--list|${WORK}/file.txt|--out|${OUT}|--min-pairs|2"
  "act_calibrate|--distortion|--list|${WORK}/file.txt|--out|${OUT}|--distortion|fisheye"
  "act_calibrate|--fix-intrinsics|--list|${WORK}/file.txt|--out|${OUT}|--fix-intrinsics=maybe"
  "act_calibrate|--alpha|--list|${WORK}/file.txt|--out|${OUT}|--alpha|2"
  "act_calibrate|--mount-xyz|--list|${WORK}/file.txt|--out|${OUT}|--mount-xyz|1,2"
  "act_calibrate|--mount-xyz|--list|${WORK}/file.txt|--out|${OUT}|--mount-xyz|nan,0,0"
  "act_calibrate|--mount-rpy-deg|--list|${WORK}/file.txt|--out|${OUT}|--mount-rpy-deg|0,200,0"
  "act_calibrate|--mount|--list|${WORK}/file.txt|--out|${OUT}|--mount|${NODIR}/mount.yml"
  "act_calibrate|--mount|--list|${WORK}/file.txt|--out|${OUT}|--mount|${WORK}/file.txt|--mount-xyz|0,0,0"
  # act_perceive
  "*act_perceive|--left|--left|${NODIR}/left.avi"
  "act_perceive|--right|--right|${NODIR}/right_%03d.png"
  "act_perceive|--recording|--recording|${NODIR}"
  "act_perceive|--recording|--recording|${WORK}|--left|${WORK}/file.txt"
  "act_perceive|--calib|--calib|${NODIR}/rig.yml"
  "act_perceive|--calib2|--calib2|${NODIR}/rig2.yml"
  "act_perceive|--t-scale|--t-scale|0"
  "act_perceive|--model|--model|${NODIR}/pose.onnx"
  "act_perceive|--config|--config|${NODIR}/pose.prototxt"
  "act_perceive|--layout|--layout|body25"
  "act_perceive|--poses|--poses|${NODIR}/poses.csv"
  "act_perceive|--mount-pitch-deg|--mount-pitch-deg|nan"
  "act_perceive|--csv|--csv|${NODIR}/out.csv"
  "act_perceive|--video|--video|${NODIR}/out.avi"
  "act_perceive|--full-frame|--full-frame=maybe"
  "act_perceive|--out|demo|--out|${WORK}/file.txt/x"
  "act_perceive|--frames|demo|--frames|0"
  "act_perceive|--aloe|demo|--aloe|${NODIR}"
  # act_onboard: every option is checked before anything connects or is written
  "act_onboard|--autopilot|--autopilot|inav"
  "act_onboard|--subject-clip|--subject-clip|${NODIR}/x.amc"
  "act_onboard|--subject-clip|--subject-clip|synthetic:runner"
  "act_onboard|--perception|--perception|lidar"
  "*act_onboard|--perception-latency|--perception-latency|nan"
  "act_onboard|--perception-latency|--perception-latency|2"
  "act_onboard|--duration|--duration|-1"
  "act_onboard|--log|--log|${WORK}/file.txt/x"
  "act_onboard|--takeoff-alt|--takeoff-alt|inf"
  "act_onboard|--takeoff-alt|--takeoff-alt|3"
  "act_onboard|--handover|--handover|maybe"
  "act_onboard|--on-exit|--on-exit|crash"
  "act_onboard|--gimbal|--gimbal|sony"
  "act_onboard|--start-distance|--start-distance|1"
  "act_onboard|--setpoint-rate|--setpoint-rate|1e6"
  "act_onboard|--geofence-radius|--geofence-radius|0"
  "act_onboard|--geofence-max-alt|--geofence-max-alt|nan"
  "act_onboard|--geofence-min-alt|--geofence-min-alt|-1"
  "act_onboard|--tracking-allowance|--tracking-allowance|1.5"
  "act_onboard|--tracking-allowance|--tracking-allowance|nan"
  "act_onboard|--escape-limit-scale|--escape-limit-scale|0.5"
  "act_onboard|--escape-emergency-scale|--escape-emergency-scale|nan"
  "act_onboard|--heading|--heading|north"
  "act_onboard|geofence.max_altitude_m|--geofence-min-alt|40|--geofence-max-alt|30"
  "act_onboard|--low-battery|--low-battery|1.5"
  "act_onboard|--subject-hold-after|--subject-hold-after|0"
  "act_onboard|--subject-lost-after|--subject-lost-after|0.5|--subject-hold-after|1"
  "act_onboard|--connect-timeout|--connect-timeout|nan"
  "act_onboard|--sysid|--sysid|0"
  "act_onboard|--compid|--compid|2.5"
  "act_onboard|--status|--status|loud"
  "act_onboard|--seed|--seed|-1"
  "act_onboard|--arm|--arm=maybe"
  "act_onboard|--no-realtime|--no-realtime=maybe"
  "act_onboard|--inject-planner-stall|--inject-planner-stall|5"
  "act_onboard|--inject-subject-dropout|--inject-subject-dropout|nan:2"
  "act_onboard|--mavlink|--mavlink|tcp:1.2.3.4:5"
  "act_onboard|--mavlink|--mavlink|udpin:0.0.0.0:99999"
  # act_onboard's cameras (--cameras and the options that go with it)
  "*act_onboard|--cameras|--cameras|lidar"
  "act_onboard|--cameras|--cameras|sbs:"
  "act_onboard|--cameras|--cameras|recording:${NODIR}"
  "act_onboard|--cameras|--cameras|live"
  "act_onboard|--left-camera|--left-camera|gst: "
  "act_onboard|--right-camera|--right-camera|"
  "act_onboard|--left-camera|--left-camera|0"
  "act_onboard|--left-camera|--cameras|sim|--left-camera|0|--right-camera|1"
  "act_onboard|--calib|--left-camera|0|--right-camera|1"
  "act_onboard|--calib|--left-camera|0|--right-camera|1|--calib|${NODIR}/rig.yml"
  "act_onboard|--calib|--cameras|sim|--calib|${WORK}/file.txt"
  "act_onboard|--calib|--calib|${WORK}/file.txt"
  "act_onboard|--camera-pitch-deg|--camera-pitch-deg|nan"
  "act_onboard|--camera-pitch-deg|--camera-pitch-deg|5"
  "act_onboard|--model|--model|${NODIR}/pose.onnx"
  "act_onboard|--model|--model|${WORK}/file.txt"
  "act_onboard|--config|--config|${NODIR}/pose.prototxt"
  "act_onboard|--layout|--layout|body25"
  "act_onboard|--record|--record|${WORK}/file.txt/x"
  "act_onboard|--record|--record|${WORK}/rec"
  "act_onboard|--camera-rate|--camera-rate|0"
  "act_onboard|--camera-size|--camera-size|752"
  "act_onboard|--camera-size|--camera-size|0x480"
  "act_onboard|--camera-size|--camera-size|752x-480"
  "act_onboard|--camera-fps|--camera-fps|0"
  "act_onboard|--camera-fps|--camera-fps|nan"
  "act_onboard|--camera-fourcc|--camera-fourcc|YUV"
  "act_onboard|--camera-fourcc|--camera-fourcc|GREY"
  "act_onboard|--camera-size|--cameras|sim|--camera-size|752x480"
  "act_onboard|--render-supersample|--render-supersample|0"
  "act_onboard|--render-supersample|--render-supersample|1.5"
  "act_onboard|--perception-timeout|--perception-timeout|nan"
  "act_onboard|--perception|--cameras|sim|--perception|stereo"
  # act_onboard filming a couple (issue 14)
  "act_onboard|--partner-clip|--partner-clip|${NODIR}/x.amc"
  "act_onboard|--partner-clip|--partner-clip|synthetic:runner"
  "act_onboard|--partner-clip|--cameras|sim|--partner-clip|synthetic:dancer"
  "act_onboard|--filming|--partner-clip|synthetic:dancer|--filming|both"
  "act_onboard|--filming|--filming|target"
  # act_vehicle_sim
  "*act_vehicle_sim|--latency|--latency|nan"
  "act_vehicle_sim|--autopilot|--autopilot|inav"
  "act_vehicle_sim|--timesync|--timesync|sometimes"
  "act_vehicle_sim|--event|--event|3:explode"
  "act_vehicle_sim|--start|--start|1"
  "act_vehicle_sim|--battery-start|--battery-start|150"
  "act_vehicle_sim|--mavlink|--mavlink|tcp:1.2.3.4:5"
  "act_vehicle_sim|--gimbal|--gimbal|sony"
  "act_vehicle_sim|--offboard-loss-action|--offboard-loss-action|panic"
  "act_vehicle_sim|--wind|--wind|1,inf"
  "act_vehicle_sim|--offboard-loss-timeout|--offboard-loss-timeout|0"
  "act_vehicle_sim|--duration|--duration|-1"
  "act_vehicle_sim|--start-airborne|--start-airborne|inf"
  "act_vehicle_sim|--log-rate|--log-rate|1000|--physics-rate|500"
  "act_vehicle_sim|--truth-log|--truth-log|${NODIR}/truth.csv"
  "act_vehicle_sim|--summary|--summary|${NODIR}/s.json"
  "act_vehicle_sim|--sysid|--sysid|0"
)
set(failed 0)
set(ran 0)
foreach(c IN LISTS cases)
  if(c MATCHES "^\\*")
    string(SUBSTRING "${c}" 1 -1 c)
  elseif(QUICK)
    continue()
  endif()
  string(REPLACE "|" ";" parts "${c}")
  list(POP_FRONT parts app option)
  set(exe "")
  foreach(a IN LISTS APPS)
    if(a MATCHES "^${app}=(.*)$")
      set(exe "${CMAKE_MATCH_1}")
    endif()
  endforeach()
  if(NOT exe)
    continue()
  endif()
  # Apps with an output directory get --out (act_perceive's is the demo's).
  set(args ${parts})
  if(app MATCHES "^(act_sim|act_refine_eval|viewpoint_eval)$" AND NOT "--out" IN_LIST args)
    list(APPEND args --out ${OUT})
  endif()
  execute_process(COMMAND ${exe} ${args} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 60)
  math(EXPR ran "${ran} + 1")
  string(FIND "${err}${out}" "${option}" pos)
  set(why "")
  if(NOT rc EQUAL 1)
    set(why "exit code ${rc}, expected 1")
  elseif(pos EQUAL -1)
    set(why "the message does not name ${option}")
  elseif(EXISTS ${OUT})
    set(why "it created ${OUT}")
  endif()
  string(REGEX REPLACE "\n.*" "" first "${err}")
  if(why)
    math(EXPR failed "${failed} + 1")
    message("FAIL ${app} ${parts}: ${why}\n  stderr: ${err}\n  stdout: ${out}")
  else()
    message("ok   ${app} ${parts}: ${first}")
  endif()
  file(REMOVE_RECURSE ${OUT})
endforeach()
message("${ran} bad values tried, ${failed} not rejected as they should be")
if(failed GREATER 0 OR ran EQUAL 0)
  message(FATAL_ERROR "apps accept bad values (above)")
endif()
