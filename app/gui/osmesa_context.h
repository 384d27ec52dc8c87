#pragma once
// The OSMesa calls, kept apart from widgets/gl_api.h: osmesa.h includes
// GL/gl.h, whose static gl* declarations clash with the function table.

namespace mt::gui::osmesa {

// A GL 3.3 core context drawing into `rgba` (width*height*4 bytes, bottom row
// first), made current. Returns nullptr on failure.
void* CreateCurrent(unsigned char* rgba, int width, int height);
void Destroy(void* context);
void* GetProcAddress(const char* name);

}  // namespace mt::gui::osmesa
