#define MT_GL_NO_RENAME
#include "widgets/gl_api.h"

#define MT_GL_DEFINE(type, name) type mtgl_##name = nullptr;
MT_GL_FUNCTIONS(MT_GL_DEFINE)
#undef MT_GL_DEFINE

namespace mt::gl {

bool LoadFunctions(GetProc get_proc, std::string* missing) {
#define MT_GL_LOAD(type, name)                                    \
  mtgl_##name = reinterpret_cast<type>(get_proc(#name));          \
  if (!mtgl_##name) {                                             \
    if (missing) *missing = #name;                                \
    return false;                                                 \
  }
  MT_GL_FUNCTIONS(MT_GL_LOAD)
#undef MT_GL_LOAD
  return true;
}

}  // namespace mt::gl
