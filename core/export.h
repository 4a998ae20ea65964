// What every public header wraps its declarations in. MSYN_BEGIN_DECLS opens
// an extern "C" block for C++ and gives what follows default visibility, so
// libmsyn.so, built with -fvisibility=hidden, exports exactly the functions
// the installed headers declare; MSYN_END_DECLS closes both. Internal headers
// (file helpers used by the CLI) do not use it: their functions stay hidden in
// the shared library and are reachable only through the static one.
// MSYN_API marks a single declaration the same way.
#ifndef MSYN_EXPORT_H
#define MSYN_EXPORT_H

#if defined(__GNUC__) || defined(__clang__)
#define MSYN_API __attribute__((visibility("default")))
#define MSYN_VISIBLE_PUSH_ _Pragma("GCC visibility push(default)")
#define MSYN_VISIBLE_POP_ _Pragma("GCC visibility pop")
#else
#define MSYN_API
#define MSYN_VISIBLE_PUSH_
#define MSYN_VISIBLE_POP_
#endif

#ifdef __cplusplus
#define MSYN_BEGIN_DECLS extern "C" { MSYN_VISIBLE_PUSH_
#define MSYN_END_DECLS MSYN_VISIBLE_POP_ }
#else
#define MSYN_BEGIN_DECLS MSYN_VISIBLE_PUSH_
#define MSYN_END_DECLS MSYN_VISIBLE_POP_
#endif

#endif
