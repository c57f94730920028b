#pragma once

namespace mvr::gl {

// True in debug builds (no NDEBUG) or when the environment has MVR_GL_DEBUG=1; MVR_GL_DEBUG=0
// switches it off in a debug build. Context creators use it to ask for a debug context.
bool glDebugRequested();

// Installs a KHR_debug callback on the current context that prints every message except
// notifications to stderr, if glDebugRequested(). Debug output is per context: call it once after
// creating (and loading) each context. Synchronous output is switched on so that a message's
// stack trace points at the offending call. Returns whether the callback was installed.
bool enableGlDebugOutput();

} // namespace mvr::gl
