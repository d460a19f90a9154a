#pragma once
// Files compiled into the library by viz/CMakeLists.txt (cmake/PushgraspEmbed.cmake): three.js
// as npm ships it (third_party/three/), and the replay page's script and style (viz/replay/).
#include <string_view>

namespace pushgrasp::viz::assets {
std::string_view ThreeModule();   ///< third_party/three/three.module.min.js
std::string_view ThreeLicense();  ///< third_party/three/LICENSE
std::string_view ThreeVersion();  ///< third_party/three/VERSION
std::string_view ReplayJs();      ///< viz/replay/replay.js
std::string_view ReplayCss();     ///< viz/replay/replay.css
}  // namespace pushgrasp::viz::assets
