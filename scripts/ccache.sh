# Sourced by the build scripts: compile through ccache when it is there (scripts/install-deps.sh installs it). The
# Python module's build (pip, in setup.sh) and the release build (test.sh) compile the library's sources with the
# same command, so the second compiles the library from the cache; a rerun on the same machine reuses both.
if command -v ccache >/dev/null 2>&1; then
  export CMAKE_C_COMPILER_LAUNCHER=${CMAKE_C_COMPILER_LAUNCHER:-ccache}
  export CMAKE_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER:-ccache}
  # No CCACHE_BASEDIR: it would rewrite the include paths relative to each build folder, and pip's build folder
  # (build/python/<tag>) is deeper than build/release, so their commands would differ again.
  export CCACHE_MAXSIZE=${CCACHE_MAXSIZE:-5G}
  # ccache hashes the compiler's name too, and CMake alone finds /usr/bin/c++ where pip's build finds g++: one
  # name for both (a CXX of the user's own wins).
  export CXX=${CXX:-g++}
  export CCACHE_COMPILERCHECK=${CCACHE_COMPILERCHECK:-content}
fi
