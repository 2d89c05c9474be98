#include "sim/sensors/gl_context.h"

#include <GL/osmesa.h>

#include <vector>

#include "core/common/expected.h"

namespace restock {

// MuJoCo renders into its own framebuffer object; the window buffer only has to exist.
constexpr int kWindowSize = 16;

struct GlContext::Impl {
  OSMesaContext context = nullptr;
  std::vector<unsigned char> window = std::vector<unsigned char>(kWindowSize * kWindowSize * 4);
};

GlContext::GlContext() : impl_(std::make_unique<Impl>()) {
  impl_->context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (!impl_->context)
    throw RestockError(MakeError(ErrorCode::kUnavailable, "OSMesa: cannot create a GL context"));
  MakeCurrent();
}

GlContext::~GlContext() {
  if (impl_->context) OSMesaDestroyContext(impl_->context);
}

void GlContext::MakeCurrent() {
  if (OSMesaGetCurrentContext() == impl_->context) return;
  if (!OSMesaMakeCurrent(impl_->context, impl_->window.data(), GL_UNSIGNED_BYTE, kWindowSize,
                         kWindowSize))
    throw RestockError(MakeError(ErrorCode::kUnavailable, "OSMesa: cannot make the context current"));
}

}  // namespace restock
