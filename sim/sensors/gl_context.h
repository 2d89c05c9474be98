// The process's off-screen OpenGL context (OSMesa, software rendering: no GPU, no display).
// One owner; renderers borrow it and must not outlive it. Not thread-safe: one rendering thread.
#pragma once

#include <memory>

namespace restock {

class GlContext {
 public:
  /// Creates and makes current an OSMesa context. Throws RestockError when OSMesa is unavailable.
  GlContext();
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  /// Makes this context current on the calling thread (cheap when already current).
  void MakeCurrent();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace restock
