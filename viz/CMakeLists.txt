# three.js (third_party/three/, from npm by scripts/vendor-three) and the replay page's script and
# style, compiled into the library: `pushgrasp view` works anywhere, offline.
set(three_dir ${PROJECT_SOURCE_DIR}/third_party/three)
set(embedded
  ThreeModule=${three_dir}/three.module.min.js
  ThreeLicense=${three_dir}/LICENSE
  ThreeVersion=${three_dir}/VERSION
  ReplayJs=${CMAKE_CURRENT_SOURCE_DIR}/replay/replay.js
  ReplayCss=${CMAKE_CURRENT_SOURCE_DIR}/replay/replay.css)
set(embedded_paths ${embedded})
list(TRANSFORM embedded_paths REPLACE "^[A-Za-z]+=" "")
list(JOIN embedded "," files_arg)
set(assets_cc ${CMAKE_CURRENT_BINARY_DIR}/replay_assets.cc)
add_custom_command(OUTPUT ${assets_cc}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${assets_cc} -DNAMESPACE=pushgrasp::viz::assets
    "-DFILES=${files_arg}" -P ${PROJECT_SOURCE_DIR}/cmake/PushgraspEmbed.cmake
  DEPENDS ${embedded_paths} ${PROJECT_SOURCE_DIR}/cmake/PushgraspEmbed.cmake
  COMMENT "Embedding three.js and the replay page")

pushgrasp_add_library(viz
  SOURCES src/draw.cc src/overview.cc src/plot.cc src/replay.cc ${assets_cc}
  PUBLIC_DEPS pushgrasp::core pushgrasp::io
  PRIVATE_DEPS pushgrasp::eval nlohmann_json::nlohmann_json)
target_include_directories(pushgrasp_viz PRIVATE src)
