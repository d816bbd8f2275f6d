# Duet engine: one source tree, two builds.
# SPDX-License-Identifier: GPL-3.0-or-later
#
#   native (g++/clang):  static library duet_core, GoogleTests (ctest), the duet-native CLI
#   WebAssembly (emcmake): duet.js + duet.wasm + duet.worker.js (pthreads, MODULARIZE)
#
# Driven by scripts/build.mjs, which first builds the spade crate (wasm/spade) for the
# host and for wasm32 and passes the archive as DUET_SPADE_LIB. By hand:
#   cmake -S wasm -B build/native -G Ninja -DCMAKE_BUILD_TYPE=Release -DDUET_SPADE_LIB=...
#   emcmake cmake -S wasm -B build/wasm -G Ninja -DCMAKE_BUILD_TYPE=Release -DDUET_SPADE_LIB=...
cmake_minimum_required(VERSION 3.24)
project(duet_engine VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

set(DUET_SPADE_LIB "" CACHE FILEPATH "libduet_spade.a for this target (built by scripts/build.mjs)")
set(DUET_EIGEN_INCLUDE_DIR "/usr/include/eigen3" CACHE PATH "Eigen 3 headers")
set(DUET_PTHREAD_POOL_SIZE "4" CACHE STRING
  "WASM: pthread workers created when the module starts, unless Module.duetPoolSize says otherwise")
# No memory growth: growth with threads makes JS heap access slow. 1 GiB holds a 10-minute take;
# pages are committed only when touched.
set(DUET_WASM_MEMORY "1073741824" CACHE STRING "WASM: fixed linear memory in bytes")
# js: C++ exceptions emulated through JS (every call that may throw goes through a JS trampoline,
# an invoke_*). wasm: WebAssembly's own; a first solve in a fresh process is slower with them (V8's
# baseline tier), warm they are about even (BENCHMARKS.md, "WebAssembly exceptions").
set(DUET_WASM_EH "js" CACHE STRING "WASM: C++ exceptions, js (-fexceptions, default) or wasm (-fwasm-exceptions)")

if(NOT DUET_SPADE_LIB OR NOT EXISTS "${DUET_SPADE_LIB}")
  message(FATAL_ERROR
    "DUET_SPADE_LIB='${DUET_SPADE_LIB}' is missing: build the spade crate first (node scripts/build.mjs does)")
endif()

# Everything under src/ is the engine (the solver files the lead adds are picked up on the next build).
file(GLOB_RECURSE DUET_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
file(GLOB_RECURSE DUET_HEADERS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.h")

# The settings' defaults, parser and report echo, generated from core/solver/settings-schema.js
# (the one declaration the CLI, the editor and settingsText read too), and the boundary's codes
# from core/solver/engine-codes.js, and the scene sections' codec from core/solver/scene-codec.js, by a Node script.
find_program(DUET_NODE NAMES node nodejs REQUIRED)
set(DUET_GENERATED "${CMAKE_BINARY_DIR}/generated")
set(DUET_SCHEMA_GEN "${CMAKE_CURRENT_SOURCE_DIR}/../scripts/gen-engine-headers.mjs")
add_custom_command(
  OUTPUT "${DUET_GENERATED}/settings_defaults.h" "${DUET_GENERATED}/settings_table.inc"
         "${DUET_GENERATED}/engine_codes.h" "${DUET_GENERATED}/scene_layout.h" "${DUET_GENERATED}/scene_sections.inc"
  COMMAND "${DUET_NODE}" "${DUET_SCHEMA_GEN}" "${DUET_GENERATED}"
  DEPENDS "${DUET_SCHEMA_GEN}" "${CMAKE_CURRENT_SOURCE_DIR}/../scripts/scene-sections-cpp.mjs"
          "${CMAKE_CURRENT_SOURCE_DIR}/../core/solver/settings-schema.js"
          "${CMAKE_CURRENT_SOURCE_DIR}/../core/solver/settings-weights.js"
          "${CMAKE_CURRENT_SOURCE_DIR}/../core/solver/engine-codes.js"
          "${CMAKE_CURRENT_SOURCE_DIR}/../core/solver/scene-codec.js"
  COMMENT "settings schema -> ${DUET_GENERATED}"
  VERBATIM)
add_custom_target(duet_settings_schema DEPENDS "${DUET_GENERATED}/settings_defaults.h"
  "${DUET_GENERATED}/settings_table.inc" "${DUET_GENERATED}/engine_codes.h" "${DUET_GENERATED}/scene_layout.h"
  "${DUET_GENERATED}/scene_sections.inc")

# CGAL: header-only, no GMP (the same exact number types natively and in WASM).
set(DUET_DEFINES CGAL_DISABLE_GMP DUET_ENGINE_VERSION="${PROJECT_VERSION}")

add_library(duet_spade STATIC IMPORTED GLOBAL)
set_target_properties(duet_spade PROPERTIES IMPORTED_LOCATION "${DUET_SPADE_LIB}")

if(EMSCRIPTEN)
  # Never -I/usr/include in WASM (it drags in glibc): a folder of symlinks to CGAL and Boost only.
  set(DUET_SYSDEPS "${CMAKE_BINARY_DIR}/sysdeps")
  file(MAKE_DIRECTORY "${DUET_SYSDEPS}")
  foreach(dep CGAL boost)
    if(NOT EXISTS "${DUET_SYSDEPS}/${dep}")
      if(NOT EXISTS "/usr/include/${dep}")
        message(FATAL_ERROR "/usr/include/${dep} is missing (apt-get install libcgal-dev libboost-dev)")
      endif()
      file(CREATE_LINK "/usr/include/${dep}" "${DUET_SYSDEPS}/${dep}" SYMBOLIC)
    endif()
  endforeach()
  # WASM has no FPU rounding modes: CGAL's interval filters must assume round-to-nearest.
  list(APPEND DUET_DEFINES CGAL_ALWAYS_ROUND_TO_NEAREST)
  # js: the interaction mesh's file catches nothing (its predicates are exact without CGAL's
  # filters, robust_predicates.h), so it is built without exception handling, its calls without
  # trampolines (a tenth of WASM preprocessing, BENCHMARKS.md); what it throws still reaches the
  # caller's catch.
  if(DUET_WASM_EH STREQUAL "js")
    set(DUET_EH -fexceptions)
    set(DUET_MESH_EH -fignore-exceptions)
  else()
    set(DUET_EH -fwasm-exceptions)
    set(DUET_MESH_EH -fwasm-exceptions)
    # clang 14 writes a landing pad's index to __wasm_lpad_context as a plain global; emcc 3.1.6's
    # threaded libunwind declares it thread_local, so its personality reads another address and no
    # typed catch matches (catch (...) does). Emscripten's own Unwind-wasm.c, built into the module
    # with the context plain, defines every symbol of that archive member, which is then not pulled.
    # Only typed catches read the context: those of the C API, on the thread that calls it.
    set(DUET_UNWIND_WASM "${EMSCRIPTEN_ROOT_PATH}/system/lib/libunwind/src/Unwind-wasm.c")
  endif()
  # -msimd128: 128-bit SIMD (every browser with WASM threads has it) for the compiler's
  # vectoriser and, through -msse2 below, Eigen's kernels (bench/wasm.mjs measures the stages).
  # The exception flag is per file (below), and the link's.
  set(DUET_WASM_FLAGS -pthread -msimd128)

  add_executable(duet ${DUET_SOURCES})
  if(DUET_UNWIND_WASM)
    enable_language(C)
    target_sources(duet PRIVATE "${DUET_UNWIND_WASM}")
    # libunwind's flags as emcc builds it (tools/system_libs.py), and the context made plain
    set(DUET_UNWIND_FLAGS -fwasm-exceptions -D__USING_WASM_EXCEPTIONS__ -DNDEBUG
      -D_LIBUNWIND_DISABLE_VISIBILITY_ANNOTATIONS -D_Thread_local= -Wno-keyword-macro)
    set_source_files_properties("${DUET_UNWIND_WASM}" PROPERTIES COMPILE_OPTIONS "${DUET_UNWIND_FLAGS}"
      INCLUDE_DIRECTORIES "${EMSCRIPTEN_ROOT_PATH}/system/lib/libunwind/include")
  endif()
  target_include_directories(duet PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src" "${DUET_GENERATED}"
    "${DUET_EIGEN_INCLUDE_DIR}" "${DUET_SYSDEPS}")
  add_dependencies(duet duet_settings_schema)
  target_compile_definitions(duet PRIVATE ${DUET_DEFINES})
  target_compile_options(duet PRIVATE ${DUET_WASM_FLAGS} -O3)
  # Eigen 3.4 has no WASM packet math and runs scalar code here. With -msse2 it takes its SSE2
  # path, whose intrinsics Emscripten maps onto WASM SIMD: the dense blocks (factorisations,
  # products) run two doubles at a time, as natively (x86-64's baseline is SSE2). Measured: the
  # constant systems' factorisation -24 %, a re-solve of the 60 s take -8 % (BENCHMARKS.md).
  # -fgnuc-version=5.99 keeps Eigen from its GCC workarounds in x86 inline assembly (those for
  # GCC < 6.3 and >= 6.0; clang says GCC 4.2 by default). CGAL's files are left out: its FPU.h
  # reads __SSE2__ as x86 and emits x86 assembly. The alignment is pinned so that an Eigen type
  # has one layout in every file.
  set(DUET_SSE_EXCLUDED "${CMAKE_CURRENT_SOURCE_DIR}/src/mesh/interaction_mesh.cpp"
    "${CMAKE_CURRENT_SOURCE_DIR}/src/api/duet_c_api.cpp")
  set(DUET_SSE_SOURCES ${DUET_SOURCES})
  list(REMOVE_ITEM DUET_SSE_SOURCES ${DUET_SSE_EXCLUDED})
  set_source_files_properties(${DUET_SSE_SOURCES} PROPERTIES COMPILE_OPTIONS "${DUET_EH};-msse2;-fgnuc-version=5.99")
  set_source_files_properties("${CMAKE_CURRENT_SOURCE_DIR}/src/api/duet_c_api.cpp"
    PROPERTIES COMPILE_OPTIONS "${DUET_EH}")
  set_source_files_properties("${CMAKE_CURRENT_SOURCE_DIR}/src/mesh/interaction_mesh.cpp"
    PROPERTIES COMPILE_OPTIONS "${DUET_MESH_EH}")
  # The block Cholesky's files throw and catch nothing and allocate only into the matrices and the
  # caller's scratch (block_banded.h), so a bad_alloc passing through them has nothing of theirs to
  # free: without exception handling their many calls into Eigen's kernels are direct, not JS
  # trampolines (invoke_*; BENCHMARKS.md, "The block Cholesky without trampolines").
  set_source_files_properties("${CMAKE_CURRENT_SOURCE_DIR}/src/solver/block_banded.cpp"
    "${CMAKE_CURRENT_SOURCE_DIR}/src/solver/lower_triangular.cpp"
    PROPERTIES COMPILE_OPTIONS "${DUET_MESH_EH};-msse2;-fgnuc-version=5.99")
  # Eigen includes <mmintrin.h> (MMX), which Emscripten does not have; none of it is used.
  set(DUET_SSE_SHIM "${CMAKE_BINARY_DIR}/sse-shim")
  file(WRITE "${DUET_SSE_SHIM}/mmintrin.h" "#pragma once\n#include <xmmintrin.h>\n")
  target_include_directories(duet PRIVATE "${DUET_SSE_SHIM}")
  target_compile_definitions(duet PRIVATE EIGEN_MAX_ALIGN_BYTES=16 EIGEN_MAX_STATIC_ALIGN_BYTES=16)
  target_link_libraries(duet PRIVATE duet_spade)
  set(DUET_EXPORTED_RUNTIME "ccall,cwrap,UTF8ToString,HEAP8,HEAPU8,HEAP32,HEAPU32,HEAPF64")
  # wasm-opt inlines every function that has one caller, whatever its size (-ocimfs -1): the
  # interaction mesh became one 23 KB function and the rotation fits part of a 9 KB local step.
  # V8 runs a function in its baseline tier until the optimising compile of the whole of it is
  # done (155 ms for that mesh function), and a long call never changes tier, so a first solve
  # ran them at baseline speed. Up to 200 of wasm-opt's units only: cold preprocessing -22 %,
  # the cold solve -12 %, warm -3 % (BENCHMARKS.md, "Smaller functions for V8's first tier").
  set(DUET_INLINE_ONE_CALLER "-sBINARYEN_EXTRA_PASSES=-ocimfs=200")
  target_link_options(duet PRIVATE
    ${DUET_WASM_FLAGS} ${DUET_EH} -O3 ${DUET_INLINE_ONE_CALLER}
    "-sINITIAL_MEMORY=${DUET_WASM_MEMORY}"
    -sALLOW_MEMORY_GROWTH=0
    -sABORTING_MALLOC=0
    -sNODEJS_CATCH_EXIT=0
    -sNODEJS_CATCH_REJECTION=0
    "-sPTHREAD_POOL_SIZE=(Module['duetPoolSize']||${DUET_PTHREAD_POOL_SIZE})"
    -sMODULARIZE=1
    -sEXPORT_NAME=createDuetModule
    -sENVIRONMENT=web,worker,node
    "-sEXPORTED_FUNCTIONS=_malloc,_free"
    "-sEXPORTED_RUNTIME_METHODS=${DUET_EXPORTED_RUNTIME}"
    -sTOTAL_STACK=5242880
    -sDEFAULT_PTHREAD_STACK_SIZE=2097152)
  set_target_properties(duet PROPERTIES SUFFIX ".js" LINK_DEPENDS "${DUET_SPADE_LIB}")
else()
  find_package(Threads REQUIRED)
  add_library(duet_core STATIC ${DUET_SOURCES} ${DUET_HEADERS})
  target_include_directories(duet_core PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/src" "${DUET_GENERATED}"
    "${DUET_EIGEN_INCLUDE_DIR}")
  add_dependencies(duet_core duet_settings_schema)
  target_compile_definitions(duet_core PUBLIC ${DUET_DEFINES})
  target_compile_options(duet_core PRIVATE -Wall -Wextra)
  # The Rust staticlib needs libpthread, libdl and libm on Linux.
  target_link_libraries(duet_core PUBLIC duet_spade Threads::Threads ${CMAKE_DL_LIBS} m)

  file(GLOB DUET_TOOL_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/tools/duet_native*.cpp")
  add_executable(duet-native ${DUET_TOOL_SOURCES})
  target_link_libraries(duet-native PRIVATE duet_core)
  add_dependencies(duet-native duet_settings_schema)

  option(DUET_BUILD_TESTS "GoogleTests (wasm/tests/*_test.cpp)" ON)
  if(DUET_BUILD_TESTS)
    enable_testing()
    find_package(GTest REQUIRED)
    include(GoogleTest)
    file(GLOB DUET_TEST_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/tests/*_test.cpp")
    add_executable(duet_tests ${DUET_TEST_SOURCES})
    target_include_directories(duet_tests PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/tests")
    target_link_libraries(duet_tests PRIVATE duet_core GTest::gtest GTest::gtest_main)
    add_dependencies(duet_tests duet_settings_schema)
    gtest_discover_tests(duet_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
  endif()
endif()
