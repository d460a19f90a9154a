#include "pushgrasp/sim/renderer.h"

#include <GL/osmesa.h>
#include <dlfcn.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "pushgrasp/sim/world.h"

namespace pushgrasp::sim {

namespace {

// OSMesa (and the LLVM it runs on, about 50 MB of resident pages once loaded) is loaded on the
// first renderer, not at program start, so the commands that never render (detect, run on recorded
// frames) do not carry it. RTLD_GLOBAL: MuJoCo's GL loader looks its functions up in the process.
struct OsMesaApi {
  decltype(&OSMesaCreateContextExt) create_context_ext = nullptr;
  decltype(&OSMesaMakeCurrent) make_current = nullptr;
  decltype(&OSMesaDestroyContext) destroy_context = nullptr;
};

const OsMesaApi& OsMesa() {
  static const OsMesaApi api = [] {
    void* lib = dlopen(PUSHGRASP_OSMESA_LIBRARY, RTLD_NOW | RTLD_GLOBAL);
    if (!lib) {
      const char* e = dlerror();
      throw std::runtime_error(std::string("OSMesa: cannot load " PUSHGRASP_OSMESA_LIBRARY ": ") +
                               (e ? e : "unknown error"));
    }
    OsMesaApi a;
    auto load = [lib](auto* fn, const char* name) {
      *fn = reinterpret_cast<std::remove_pointer_t<decltype(fn)>>(dlsym(lib, name));
      if (!*fn) throw std::runtime_error(std::string("OSMesa: no symbol ") + name);
    };
    load(&a.create_context_ext, "OSMesaCreateContextExt");
    load(&a.make_current, "OSMesaMakeCurrent");
    load(&a.destroy_context, "OSMesaDestroyContext");
    return a;
  }();
  return api;
}

}  // namespace

struct DepthRenderer::Impl {
  OSMesaContext gl = nullptr;
  std::vector<unsigned char> gl_buffer;
  int gl_w = 0, gl_h = 0;
  mjrContext con;
  mjvScene scn;
  mjvOption opt;
  mjvCamera cam;
  mjvPerturb pert;
  std::vector<unsigned char> rgb;
  std::vector<float> zbuf;
  std::vector<int> seg_to_geom;

  void MakeCurrent() {
    if (!OsMesa().make_current(gl, gl_buffer.data(), GL_UNSIGNED_BYTE, gl_w, gl_h))
      throw std::runtime_error("OSMesaMakeCurrent failed");
  }

  ~Impl() {
    if (gl) {
      OsMesa().make_current(gl, gl_buffer.data(), GL_UNSIGNED_BYTE, gl_w, gl_h);
      mjr_freeContext(&con);
      mjv_freeScene(&scn);
      OsMesa().destroy_context(gl);
    }
  }
};

DepthRenderer::DepthRenderer(const mjModel* m) : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.gl = OsMesa().create_context_ext(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (!s.gl) throw std::runtime_error("OSMesa: cannot create an offscreen GL context");
  s.gl_w = 64;
  s.gl_h = 64;
  s.gl_buffer.assign(static_cast<std::size_t>(s.gl_w) * s.gl_h * 4, 0);
  s.MakeCurrent();
  mjv_defaultScene(&s.scn);
  mjv_makeScene(m, &s.scn, 2000);
  mjr_defaultContext(&s.con);
  mjr_makeContext(m, &s.con, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &s.con);
  if (s.con.currentBuffer != mjFB_OFFSCREEN)
    throw std::runtime_error("MuJoCo: the offscreen framebuffer is not supported");
  mjv_defaultOption(&s.opt);
  s.opt.geomgroup[kHiddenGeomGroup] = 0;
  mjv_defaultCamera(&s.cam);
  mjv_defaultPerturb(&s.pert);
}

DepthRenderer::~DepthRenderer() = default;

void DepthRenderer::Render(const mjModel* m, mjData* d, const CameraIntrinsics& K,
                           const Eigen::Isometry3d& X_WC, DepthImage* depth,
                           std::vector<int>* geom_ids) {
  K.Validate();
  if (std::abs(K.fx - K.fy) > 1e-6 * K.fx)
    throw std::invalid_argument("DepthRenderer: pixels must be square (fx == fy)");
  Impl& s = *impl_;
  if (K.width > s.con.offWidth || K.height > s.con.offHeight)
    throw std::invalid_argument("DepthRenderer: image " + std::to_string(K.width) + "x" +
                                std::to_string(K.height) + " exceeds the offscreen buffer " +
                                std::to_string(s.con.offWidth) + "x" +
                                std::to_string(s.con.offHeight));
  s.MakeCurrent();
  mjv_updateScene(m, d, &s.opt, &s.pert, &s.cam, mjCAT_ALL, &s.scn);

  const Eigen::Matrix3d& R = X_WC.linear();
  const Eigen::Vector3d& t = X_WC.translation();
  const double n = kRenderNear;
  for (mjvGLCamera& c : s.scn.camera) {
    for (int i = 0; i < 3; ++i) {
      c.pos[i] = static_cast<float>(t[i]);
      c.forward[i] = static_cast<float>(R(i, 2));
      c.up[i] = static_cast<float>(-R(i, 1));
    }
    c.frustum_near = static_cast<float>(n);
    c.frustum_far = static_cast<float>(kRenderFar);
    c.frustum_center = static_cast<float>(n * (0.5 * K.width - K.cx - 0.5) / K.fx);
    c.frustum_top = static_cast<float>(n * (K.cy + 0.5) / K.fy);
    c.frustum_bottom = static_cast<float>(-n * (K.height - K.cy - 0.5) / K.fy);
  }
  s.scn.enabletransform = 0;
  s.scn.stereo = mjSTEREO_NONE;
  for (int f = 0; f < mjNRNDFLAG; ++f) s.scn.flags[f] = 0;
  s.scn.flags[mjRND_SEGMENT] = 1;
  s.scn.flags[mjRND_IDCOLOR] = 1;
  s.scn.flags[mjRND_CULL_FACE] = 1;

  s.seg_to_geom.assign(s.scn.ngeom + 1, -1);
  for (int i = 0; i < s.scn.ngeom; ++i) {
    const mjvGeom& g = s.scn.geoms[i];
    if (g.segid >= 0 && g.segid < s.scn.ngeom && g.objtype == mjOBJ_GEOM)
      s.seg_to_geom[g.segid] = g.objid;
  }

  const mjrRect viewport = {0, 0, K.width, K.height};
  mjr_render(viewport, &s.scn, &s.con);
  const std::size_t np = static_cast<std::size_t>(K.width) * K.height;
  s.rgb.resize(3 * np);
  s.zbuf.resize(np);
  mjr_readPixels(s.rgb.data(), s.zbuf.data(), viewport, &s.con);

  depth->width = K.width;
  depth->height = K.height;
  depth->depth_m.resize(np);
  geom_ids->resize(np);
  const double zn = kRenderNear, zf = kRenderFar;
  for (int v = 0; v < K.height; ++v) {
    const std::size_t src_row = static_cast<std::size_t>(K.height - 1 - v) * K.width;
    const std::size_t dst_row = static_cast<std::size_t>(v) * K.width;
    for (int u = 0; u < K.width; ++u) {
      const std::size_t i = src_row + u;
      const double zb = s.zbuf[i];
      depth->depth_m[dst_row + u] =
          zb >= 1.0 ? 0.0f : static_cast<float>(zn / (1.0 - zb * (1.0 - zn / zf)));
      const int id = s.rgb[3 * i] | (s.rgb[3 * i + 1] << 8) | (s.rgb[3 * i + 2] << 16);
      const int seg = id - 1;
      (*geom_ids)[dst_row + u] =
          seg >= 0 && seg < static_cast<int>(s.seg_to_geom.size()) ? s.seg_to_geom[seg] : -1;
    }
  }
}

}  // namespace pushgrasp::sim
