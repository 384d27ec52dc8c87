#include "app/gui/osmesa_context.h"

#include <GL/osmesa.h>

namespace mt::gui::osmesa {

void* CreateCurrent(unsigned char* rgba, int width, int height) {
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         24,
                         OSMESA_PROFILE,
                         OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         3,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         3,
                         0};
  OSMesaContext ctx = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!ctx) return nullptr;
  if (!OSMesaMakeCurrent(ctx, rgba, GL_UNSIGNED_BYTE, width, height)) {
    OSMesaDestroyContext(ctx);
    return nullptr;
  }
  return ctx;
}

void Destroy(void* context) { OSMesaDestroyContext(static_cast<OSMesaContext>(context)); }

void* GetProcAddress(const char* name) { return reinterpret_cast<void*>(OSMesaGetProcAddress(name)); }

}  // namespace mt::gui::osmesa
