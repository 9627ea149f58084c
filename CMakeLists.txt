# niff: library, CLI, tests, benchmarks and fuzz programs.
# Sources are globbed with CONFIGURE_DEPENDS, so adding a file to src/ (any of its rooms), cli/,
# tests/, bench/ or fuzz/ needs no edit here; the next build re-globs. Inside src/, includes
# name the room: #include "format/schema.h".

# 3.15: CMAKE_CROSSCOMPILING_EMULATOR may be a list (command + arguments).
cmake_minimum_required(VERSION 3.15)
project(niff VERSION 0.1.0 DESCRIPTION "Nintendo 64 NIFF file format library" LANGUAGES C)

option(NIFF_WERROR "Treat compiler warnings as errors" OFF)
option(NIFF_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(NIFF_BUILD_CLI "Build the niff command-line tool" ON)
option(NIFF_BUILD_TESTS "Build the tests and register them with ctest" ON)
option(NIFF_BUILD_BENCH "Build the benchmarks (configure with -DCMAKE_BUILD_TYPE=Release to measure)" ON)
option(NIFF_BUILD_FUZZ "Build the fuzz targets as corpus replay programs" OFF)
option(NIFF_LIBFUZZER "With NIFF_BUILD_FUZZ and clang, also build libFuzzer programs" ON)
# PNG images in exported glTF / OBJ files, through libspng (Debian: libspng-dev). Without it
# (or where it is absent, e.g. the MIPS cross build) the exporters leave textures out.
option(NIFF_PNG "Encode exported textures as PNG with libspng when it is found" ON)

# With no build type given (single-config generators), build optimised: a plain
# `cmake -B build` is what users install and benchmark.
if(NOT CMAKE_CONFIGURATION_TYPES AND NOT CMAKE_BUILD_TYPE)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type (Debug, Release, RelWithDebInfo, MinSizeRel)" FORCE)
endif()

include(GNUInstallDirs)

# Strict C11 without GNU extensions: the library must build with any C11 compiler.
set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)

# Directory-wide, so tests, benchmarks and fuzz programs are held to the same bar as the library.
add_compile_options(-Wall -Wextra -Wpedantic -Wshadow)
# 64-bit file offsets and inode numbers on 32-bit hosts too (the MIPS build): without them,
# readdir fails with EOVERFLOW under qemu-user on filesystems with 64-bit directory cookies,
# and a test that lists ../shared/real finds nothing. The public API has no off_t.
add_compile_definitions(_FILE_OFFSET_BITS=64)
if(NIFF_WERROR)
    add_compile_options(-Werror)
endif()
if(NIFF_SANITIZE)
    set(NIFF_SANITIZE_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
    add_compile_options(${NIFF_SANITIZE_FLAGS})
    add_link_options(${NIFF_SANITIZE_FLAGS})
endif()

# The SDK's real files and the judges (../shared beside the clone). Tests that need one skip
# where it is missing, and fail instead with NIFF_REQUIRE_REAL=1 in the environment (.ci/run).
set(NIFF_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "The shared/ folder of real NIFF files")
# Tests that run the CLI prefix it with this (space-separated, "" when native):
# under qemu-user, a program that the test execs through the shell runs on the host.
set(NIFF_EMULATOR "")
if(CMAKE_CROSSCOMPILING AND CMAKE_CROSSCOMPILING_EMULATOR)
    list(JOIN CMAKE_CROSSCOMPILING_EMULATOR " " NIFF_EMULATOR)
endif()

# ---------------------------------------------------------------- library
file(GLOB_RECURSE NIFF_SOURCES CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/src/*.c")
file(GLOB_RECURSE NIFF_PRIVATE_HEADERS CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/src/*.h")
file(GLOB NIFF_PUBLIC_HEADERS CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/include/niff/*.h")
if(NOT NIFF_SOURCES)
    message(FATAL_ERROR "src/ has no .c files: there is no library to build yet")
endif()

# The sources compile once, into an object library, for two archives: libniff
# (static by default, shared with -DBUILD_SHARED_LIBS=ON), which exports only the
# public niff_* API, and niff_internal, a static archive of the same objects for
# the programs of this tree that call internal niffi_* functions (tests,
# benchmarks, fuzz replay). Where libniff is static, the two are one.
# The renderer gives the same pixels on every machine: no multiply-add is fused
# (src/render/render_internal.h).
file(GLOB NIFF_RENDER_SOURCES CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/src/render/*.c")
set_source_files_properties(${NIFF_RENDER_SOURCES} PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
add_library(niff_objects OBJECT ${NIFF_SOURCES} ${NIFF_PRIVATE_HEADERS} ${NIFF_PUBLIC_HEADERS})
target_include_directories(niff_objects
    PUBLIC "${PROJECT_SOURCE_DIR}/include"
    PRIVATE "${PROJECT_SOURCE_DIR}/src")
target_compile_definitions(niff_objects PRIVATE NIFF_VERSION_STRING="${PROJECT_VERSION}")
if(BUILD_SHARED_LIBS)
    set_target_properties(niff_objects PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()

add_library(niff $<TARGET_OBJECTS:niff_objects>)
add_library(niff::niff ALIAS niff)
target_include_directories(niff PUBLIC
    "$<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>"
    "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
# PUBLIC: the library's own calls (sqrtf, acosf, ...) need libm, and a static
# libniff passes it on to whatever links it.
target_link_libraries(niff PUBLIC m)
# Before 1.0 a minor release may break the ABI, so the soname carries major.minor.
set_target_properties(niff PROPERTIES
    VERSION ${PROJECT_VERSION}
    SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
if(BUILD_SHARED_LIBS)
    # Only niff_* leaves the shared library (cmake/niff.map); niffi_* stay inside.
    include(CheckCSourceCompiles)
    set(CMAKE_REQUIRED_LINK_OPTIONS "-Wl,--version-script=${PROJECT_SOURCE_DIR}/cmake/niff.map")
    check_c_source_compiles("int main(void) { return 0; }" NIFF_HAVE_VERSION_SCRIPT)
    unset(CMAKE_REQUIRED_LINK_OPTIONS)
    if(NIFF_HAVE_VERSION_SCRIPT)
        target_link_options(niff PRIVATE "-Wl,--version-script=${PROJECT_SOURCE_DIR}/cmake/niff.map")
        set_property(TARGET niff APPEND PROPERTY LINK_DEPENDS "${PROJECT_SOURCE_DIR}/cmake/niff.map")
    else()
        message(WARNING "the linker takes no --version-script: libniff exports its internal symbols too")
    endif()
    add_library(niff_internal STATIC $<TARGET_OBJECTS:niff_objects>)
    target_include_directories(niff_internal PUBLIC "${PROJECT_SOURCE_DIR}/include")
    target_link_libraries(niff_internal PUBLIC m)
    set(NIFF_INTERNAL_LIB niff_internal)
else()
    set(NIFF_INTERNAL_LIB niff)
endif()

# find_path / find_library honour the cross toolchain's root path, so a cross build never
# picks up the host's library.
set(NIFF_PC_SPNG "")
set(NIFF_PC_SPNG_MODULE "")
set(NIFF_HAVE_SPNG OFF)
if(NIFF_PNG)
    find_path(NIFF_SPNG_INCLUDE_DIR spng.h)
    find_library(NIFF_SPNG_LIBRARY spng)
    if(NIFF_SPNG_INCLUDE_DIR AND NIFF_SPNG_LIBRARY)
        set(NIFF_HAVE_SPNG ON)
        target_compile_definitions(niff_objects PRIVATE NIFF_HAVE_SPNG=1)
        target_include_directories(niff_objects SYSTEM PRIVATE "${NIFF_SPNG_INCLUDE_DIR}")
        # Linked as a target, not as a path: a static libniff's exported link interface then
        # names niff::spng, which the installed niffConfig.cmake finds again on the consumer's
        # machine (cmake/niffConfig.cmake.in), instead of this machine's file path.
        get_filename_component(NIFF_SPNG_LIBRARY_DIR "${NIFF_SPNG_LIBRARY}" DIRECTORY)
        add_library(niff::spng UNKNOWN IMPORTED)
        set_target_properties(niff::spng PROPERTIES IMPORTED_LOCATION "${NIFF_SPNG_LIBRARY}")
        target_link_libraries(niff PRIVATE niff::spng)
        if(NOT NIFF_INTERNAL_LIB STREQUAL "niff")
            target_link_libraries(${NIFF_INTERNAL_LIB} PUBLIC niff::spng)
        endif()
        # niff.pc names libspng by its pkg-config module where that module describes the
        # library found here (Debian's spng.pc), so that pkg-config --static also adds what a
        # static libspng needs (zlib); else as -lspng. The host's pkg-config knows nothing of
        # a cross build's sysroot.
        set(NIFF_PC_SPNG_MODULE "")
        if(NOT CMAKE_CROSSCOMPILING)
            find_package(PkgConfig QUIET)
            if(PKG_CONFIG_FOUND)
                pkg_check_modules(NIFF_SPNG_PC QUIET spng)
                if(NIFF_SPNG_PC_FOUND AND NIFF_SPNG_PC_LIBDIR STREQUAL NIFF_SPNG_LIBRARY_DIR)
                    set(NIFF_PC_SPNG_MODULE spng)
                endif()
            endif()
        endif()
        if(NOT NIFF_PC_SPNG_MODULE)
            set(NIFF_PC_SPNG " -lspng")
        endif()
    endif()
endif()
message(STATUS "niff: PNG export (libspng): ${NIFF_HAVE_SPNG}")

# A program built in this tree that may reach into the library's internals
# (tests, benchmarks, fuzz replay) and find the sample data.
function(niff_add_internal_program name)
    add_executable(${name} ${ARGN})
    target_link_libraries(${name} PRIVATE ${NIFF_INTERNAL_LIB})
    target_include_directories(${name} PRIVATE "${PROJECT_SOURCE_DIR}/src")
    target_compile_definitions(${name} PRIVATE
        NIFF_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
        NIFF_SHARED_DIR="${NIFF_SHARED_DIR}")
endfunction()

# ---------------------------------------------------------------- Assimp front end
# niff import reads models through Debian's libassimp-dev (frontend/assimp/, a static library
# the CLI and the model tests link; libniff itself never depends on Assimp). AUTO builds it where
# Assimp is found, ON requires it, OFF leaves it out; without it niff import says so and exits 1.
# Cross builds look only in their sysroot (find_package), never at the host's pkg-config.
set(NIFF_IMPORT_ASSIMP AUTO CACHE STRING "Build niff import's Assimp front end: AUTO, ON or OFF")
set_property(CACHE NIFF_IMPORT_ASSIMP PROPERTY STRINGS AUTO ON OFF)
set(NIFF_ASSIMP_LIBS "")
if(NOT NIFF_IMPORT_ASSIMP STREQUAL "OFF")
    find_package(assimp CONFIG QUIET)
    if(TARGET assimp::assimp)
        set(NIFF_ASSIMP_LIBS assimp::assimp)
    elseif(NOT CMAKE_CROSSCOMPILING)
        find_package(PkgConfig QUIET)
        if(PKG_CONFIG_FOUND)
            pkg_check_modules(NIFF_ASSIMP_PC QUIET IMPORTED_TARGET assimp)
            if(NIFF_ASSIMP_PC_FOUND)
                set(NIFF_ASSIMP_LIBS PkgConfig::NIFF_ASSIMP_PC)
            endif()
        endif()
    endif()
    if(NOT NIFF_ASSIMP_LIBS AND NIFF_IMPORT_ASSIMP STREQUAL "ON")
        message(FATAL_ERROR "NIFF_IMPORT_ASSIMP=ON but Assimp was not found (apt-get install libassimp-dev)")
    elseif(NOT NIFF_ASSIMP_LIBS)
        message(STATUS "Assimp not found: niff import is built without its front end")
    endif()
endif()
if(NIFF_ASSIMP_LIBS)
    file(GLOB NIFF_ASSIMP_SOURCES CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/frontend/assimp/*.c")
    add_library(niff_assimp STATIC ${NIFF_ASSIMP_SOURCES})
    target_include_directories(niff_assimp PUBLIC "${PROJECT_SOURCE_DIR}/frontend/assimp")
    target_link_libraries(niff_assimp PUBLIC niff ${NIFF_ASSIMP_LIBS})
    # Textures: PNG through libspng (found above for the exporter), JPEG through libjpeg, each
    # where found (else such textures are left out, with a note).
    if(NIFF_HAVE_SPNG)
        target_include_directories(niff_assimp SYSTEM PRIVATE "${NIFF_SPNG_INCLUDE_DIR}")
        target_link_libraries(niff_assimp PRIVATE "${NIFF_SPNG_LIBRARY}")
        target_compile_definitions(niff_assimp PRIVATE NIFF_HAVE_SPNG=1)
    endif()
    find_package(JPEG QUIET)
    if(JPEG_FOUND)
        target_link_libraries(niff_assimp PRIVATE JPEG::JPEG)
        target_compile_definitions(niff_assimp PRIVATE NIFF_HAVE_JPEG=1)
    endif()
    message(STATUS "niff import: Assimp front end on (PNG: ${NIFF_HAVE_SPNG}, JPEG: ${JPEG_FOUND})")
endif()

# ---------------------------------------------------------------- CLI
# The target is niff_cli because the library owns the target name niff; the file is still niff.
if(NIFF_BUILD_CLI)
    file(GLOB NIFF_CLI_SOURCES CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/cli/*.c")
    file(GLOB NIFF_CLI_HEADERS CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/cli/*.h")
    # Warn rather than fail, so the library and its tests build while cli/ is still being written.
    if(NIFF_CLI_SOURCES)
        # niff view's page and the three.js it runs on, carried by the binary (cli/embed.h), so
        # that an installed niff writes a working page anywhere.
        set(NIFF_EMBED_FILES
            cli/view/view.html cli/view/view.css cli/view/view.js
            third_party/three/LICENSE
            third_party/three/build/three.core.js third_party/three/build/three.module.js
            third_party/three/examples/jsm/loaders/GLTFLoader.js
            third_party/three/examples/jsm/controls/OrbitControls.js
            third_party/three/examples/jsm/utils/BufferGeometryUtils.js
            third_party/three/examples/jsm/utils/SkeletonUtils.js)
        list(TRANSFORM NIFF_EMBED_FILES PREPEND "${PROJECT_SOURCE_DIR}/" OUTPUT_VARIABLE NIFF_EMBED_PATHS)
        list(JOIN NIFF_EMBED_FILES "," NIFF_EMBED_LIST)
        add_custom_command(OUTPUT "${PROJECT_BINARY_DIR}/cli_embed.c"
            COMMAND "${CMAKE_COMMAND}" "-DOUT=${PROJECT_BINARY_DIR}/cli_embed.c"
                "-DBASE=${PROJECT_SOURCE_DIR}" "-DFILES=${NIFF_EMBED_LIST}"
                -P "${PROJECT_SOURCE_DIR}/cmake/embed.cmake"
            DEPENDS ${NIFF_EMBED_PATHS} "${PROJECT_SOURCE_DIR}/cmake/embed.cmake"
            COMMENT "Embedding niff view's page and three.js"
            VERBATIM)
        add_library(niff_cli_embed OBJECT "${PROJECT_BINARY_DIR}/cli_embed.c")
        target_include_directories(niff_cli_embed PRIVATE "${PROJECT_SOURCE_DIR}/cli")
        add_executable(niff_cli ${NIFF_CLI_SOURCES} ${NIFF_CLI_HEADERS} $<TARGET_OBJECTS:niff_cli_embed>)
        set_target_properties(niff_cli PROPERTIES OUTPUT_NAME niff)
        # Public API only: no src/ on the include path.
        target_link_libraries(niff_cli PRIVATE niff)
        target_compile_definitions(niff_cli PRIVATE NIFF_VERSION_STRING="${PROJECT_VERSION}")
        # niff import runs niff-import, the same CLI sources built with the Assimp front end, as
        # a child process (cli/import_run.c): niff itself never loads libassimp, and Assimp's
        # crashes and hangs end the child, not niff (docs/decisions.md). niff-import sits beside
        # niff in the build tree and in LIBEXECDIR/niff when installed.
        if(TARGET niff_assimp)
            set(NIFF_IMPORT_HELPER_DIR "${CMAKE_INSTALL_LIBEXECDIR}/niff")
            file(RELATIVE_PATH NIFF_BIN_TO_HELPER
                "${CMAKE_INSTALL_FULL_BINDIR}" "${CMAKE_INSTALL_FULL_LIBEXECDIR}/niff")
            target_compile_definitions(niff_cli PRIVATE
                NIFF_IMPORT_HELPER="niff-import"
                NIFF_IMPORT_HELPER_REL="${NIFF_BIN_TO_HELPER}"
                NIFF_IMPORT_HELPER_FULL="${CMAKE_INSTALL_FULL_LIBEXECDIR}/niff/niff-import")
            add_executable(niff_import_helper ${NIFF_CLI_SOURCES} ${NIFF_CLI_HEADERS}
                $<TARGET_OBJECTS:niff_cli_embed>)
            set_target_properties(niff_import_helper PROPERTIES OUTPUT_NAME niff-import)
            target_link_libraries(niff_import_helper PRIVATE niff niff_assimp)
            target_compile_definitions(niff_import_helper PRIVATE
                NIFF_HAVE_ASSIMP=1 NIFF_IMPORT_CHILD=1 NIFF_VERSION_STRING="${PROJECT_VERSION}")
            add_dependencies(niff_cli niff_import_helper)
            file(RELATIVE_PATH NIFF_HELPER_TO_LIB
                "${CMAKE_INSTALL_FULL_LIBEXECDIR}/niff" "${CMAKE_INSTALL_FULL_LIBDIR}")
        endif()
        # niff import --target n64 orders triangles with meshoptimizer's meshlets where it is
        # found (Debian: libmeshoptimizer-dev, a CMake package; AUTO/ON/OFF as for Assimp); the
        # library never depends on it, and without it the built-in order is used.
        set(NIFF_MESHOPT AUTO CACHE STRING "Order import --target n64 triangles with meshoptimizer: AUTO, ON or OFF")
        set_property(CACHE NIFF_MESHOPT PROPERTY STRINGS AUTO ON OFF)
        if(NOT NIFF_MESHOPT STREQUAL "OFF")
            find_package(meshoptimizer CONFIG QUIET)
            if(TARGET meshoptimizer::meshoptimizer)
                foreach(t niff_cli niff_import_helper) # the child does the work
                    if(TARGET ${t})
                        target_link_libraries(${t} PRIVATE meshoptimizer::meshoptimizer)
                        target_compile_definitions(${t} PRIVATE NIFF_HAVE_MESHOPT=1)
                    endif()
                endforeach()
            elseif(NIFF_MESHOPT STREQUAL "ON")
                message(FATAL_ERROR "NIFF_MESHOPT=ON but meshoptimizer was not found (apt-get install libmeshoptimizer-dev)")
            endif()
        endif()
        message(STATUS "niff import --target n64: meshoptimizer ${meshoptimizer_FOUND}")
        # The installed niff finds a shared libniff relative to itself ($ORIGIN), so
        # an installed tree works from any prefix and after it is moved. Not where
        # libdir is one the loader searches anyway (/usr/lib/...).
        file(RELATIVE_PATH NIFF_BIN_TO_LIB
            "${CMAKE_INSTALL_FULL_BINDIR}" "${CMAKE_INSTALL_FULL_LIBDIR}")
        list(FIND CMAKE_C_IMPLICIT_LINK_DIRECTORIES "${CMAKE_INSTALL_FULL_LIBDIR}" NIFF_LIBDIR_IMPLICIT)
        if(BUILD_SHARED_LIBS AND NIFF_LIBDIR_IMPLICIT EQUAL -1)
            set_target_properties(niff_cli PROPERTIES INSTALL_RPATH "$ORIGIN/${NIFF_BIN_TO_LIB}")
            # RUNPATH rather than the older RPATH, so LD_LIBRARY_PATH can still override it.
            target_link_options(niff_cli PRIVATE "LINKER:--enable-new-dtags")
            if(TARGET niff_import_helper)
                set_target_properties(niff_import_helper PROPERTIES
                    INSTALL_RPATH "$ORIGIN/${NIFF_HELPER_TO_LIB}")
                target_link_options(niff_import_helper PRIVATE "LINKER:--enable-new-dtags")
            endif()
        endif()
    else()
        message(WARNING "cli/ has no .c files: the niff CLI is not built")
    endif()
endif()

# ---------------------------------------------------------------- examples
# make_examples OUTDIR writes arm.niff, arm_bend.niff and cube_niff1.niff (examples/README.md)
# with the builder.
add_executable(make_examples "${PROJECT_SOURCE_DIR}/examples/make_examples.c")
target_link_libraries(make_examples PRIVATE niff)

# ---------------------------------------------------------------- tests
if(NIFF_BUILD_TESTS)
    enable_testing()
    file(GLOB NIFF_TEST_SOURCES CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/tests/test_*.c")
    # Every test is in the inner loop's `ctest -L quick` (under 15 s in all) but these,
    # the sweeps that take seconds each; a new test over about a second goes here.
    set(NIFF_SLOW_TESTS test_alloc test_damage test_check_damage)
    foreach(source IN LISTS NIFF_TEST_SOURCES)
        get_filename_component(name "${source}" NAME_WE)
        niff_add_internal_program(${name} "${source}")
        # NIFF_CLI_PATH is "" without the CLI, so a test can skip instead of failing to compile.
        if(TARGET niff_cli)
            target_compile_definitions(${name} PRIVATE NIFF_CLI_PATH="$<TARGET_FILE:niff_cli>")
            add_dependencies(${name} niff_cli)
        else()
            target_compile_definitions(${name} PRIVATE NIFF_CLI_PATH="")
        endif()
        target_compile_definitions(${name} PRIVATE NIFF_EMULATOR="${NIFF_EMULATOR}")
        add_test(NAME ${name} COMMAND ${name})
        # test.h's test_summary() exits 77 when tests skipped and none failed.
        set_tests_properties(${name} PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)
        if(NOT name IN_LIST NIFF_SLOW_TESTS)
            set_tests_properties(${name} PROPERTIES LABELS quick)
        endif()
    endforeach()
    # test_alloc_promise counts the C library's allocator calls through GNU ld's --wrap
    # (gcc or clang on Linux); elsewhere it only skips.
    if(TARGET test_alloc_promise AND CMAKE_SYSTEM_NAME STREQUAL "Linux"
       AND CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
        include(CheckCSourceCompiles)
        set(CMAKE_REQUIRED_LINK_OPTIONS "-Wl,--wrap=malloc")
        check_c_source_compiles("#include <stdlib.h>
void *__real_malloc(size_t n);
void *__wrap_malloc(size_t n) { return __real_malloc(n); }
int main(void) { void *p = malloc(1); free(p); return 0; }" NIFF_HAVE_LD_WRAP)
        unset(CMAKE_REQUIRED_LINK_OPTIONS)
        if(NIFF_HAVE_LD_WRAP)
            target_compile_definitions(test_alloc_promise PRIVATE NIFF_ALLOC_WRAP=1)
            target_link_options(test_alloc_promise PRIVATE
                "-Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc,--wrap=free")
        endif()
    endif()
    # The independent glTF evaluator (tests/gltf_eval.h) reads JSON with cJSON, not with
    # niff's code; without libcjson (e.g. the MIPS cross build) its test only skips.
    find_path(NIFF_CJSON_INCLUDE_DIR cjson/cJSON.h)
    find_library(NIFF_CJSON_LIBRARY cjson)
    if(TARGET test_gltf_eval AND NIFF_CJSON_INCLUDE_DIR AND NIFF_CJSON_LIBRARY)
        target_compile_definitions(test_gltf_eval PRIVATE NIFF_HAVE_CJSON=1)
        target_include_directories(test_gltf_eval SYSTEM PRIVATE "${NIFF_CJSON_INCLUDE_DIR}")
        target_link_libraries(test_gltf_eval PRIVATE "${NIFF_CJSON_LIBRARY}")
    endif()
    message(STATUS "niff: glTF evaluator test (cJSON): ${NIFF_CJSON_LIBRARY}")
    # The rooms of src/ as layers (tests/layers.sh): includes, and the symbols each object of the
    # library takes from another room's objects (with the toolchain's nm, where there is one).
    find_program(NIFF_BASH bash)
    if(NIFF_BASH)
        set(NIFF_LAYERS_NM "")
        if(CMAKE_NM)
            set(NIFF_LAYERS_NM "${CMAKE_NM}" "$<TARGET_OBJECTS:niff_objects>")
        endif()
        add_test(NAME layers COMMAND "${NIFF_BASH}" "${PROJECT_SOURCE_DIR}/tests/layers.sh"
            "${PROJECT_SOURCE_DIR}" ${NIFF_LAYERS_NM})
        set_tests_properties(layers PROPERTIES LABELS quick)
    endif()
    if(TARGET test_import AND TARGET niff_assimp)
        target_compile_definitions(test_import PRIVATE NIFF_TEST_HAVE_ASSIMP=1)
    endif()
    if(TARGET test_gltf_eval AND TARGET niff_assimp)
        target_compile_definitions(test_gltf_eval PRIVATE NIFF_TEST_HAVE_ASSIMP=1)
    endif()
    if(TARGET test_n64 AND TARGET niff_assimp)
        target_compile_definitions(test_n64 PRIVATE NIFF_TEST_HAVE_ASSIMP=1)
    endif()
    if(TARGET test_optimize AND TARGET niff_assimp)
        target_compile_definitions(test_optimize PRIVATE NIFF_TEST_HAVE_ASSIMP=1)
    endif()
    if(TARGET test_raw AND TARGET niff_assimp)
        target_compile_definitions(test_raw PRIVATE NIFF_TEST_HAVE_ASSIMP=1)
    endif()
    # tests/assimp/: niff import on Debian's assimp-testmodels, against poses computed from
    # Assimp's own scene (needs the front end, and libcjson to read niff pose --json).
    if(TARGET niff_assimp AND TARGET niff_cli)
        if(NIFF_CJSON_INCLUDE_DIR AND NIFF_CJSON_LIBRARY)
            # public API and the front end only
            add_executable(test_import_models "${PROJECT_SOURCE_DIR}/tests/assimp/test_import_models.c")
            target_link_libraries(test_import_models PRIVATE niff_assimp "${NIFF_CJSON_LIBRARY}")
            target_include_directories(test_import_models PRIVATE "${PROJECT_SOURCE_DIR}/tests")
            target_include_directories(test_import_models SYSTEM PRIVATE "${NIFF_CJSON_INCLUDE_DIR}")
            if(NIFF_HAVE_SPNG) # to decode a PNG texture the test compares with
                target_include_directories(test_import_models SYSTEM PRIVATE "${NIFF_SPNG_INCLUDE_DIR}")
                target_link_libraries(test_import_models PRIVATE "${NIFF_SPNG_LIBRARY}")
                target_compile_definitions(test_import_models PRIVATE NIFF_HAVE_SPNG=1)
            endif()
            target_compile_definitions(test_import_models PRIVATE
                NIFF_CLI_PATH="$<TARGET_FILE:niff_cli>" NIFF_EMULATOR="${NIFF_EMULATOR}"
                NIFF_SHARED_DIR="${NIFF_SHARED_DIR}")
            add_dependencies(test_import_models niff_cli)
            add_test(NAME test_import_models COMMAND test_import_models)
            set_tests_properties(test_import_models PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)
        else()
            message(WARNING "libcjson not found: test_import_models is not built")
        endif()
    endif()
endif()

# ---------------------------------------------------------------- benchmarks
# -O3 applies to the benchmark's own file; the library follows CMAKE_BUILD_TYPE,
# so build with -DCMAKE_BUILD_TYPE=Release before reading any numbers.
# bench_skin also measures threads (a small pthreads pool): the library itself needs none.
if(NIFF_BUILD_BENCH)
    find_package(Threads REQUIRED)
    file(GLOB NIFF_BENCH_SOURCES CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/bench/*.c")
    foreach(source IN LISTS NIFF_BENCH_SOURCES)
        get_filename_component(name "${source}" NAME_WE)
        string(REGEX REPLACE "^bench_" "" name "${name}")
        niff_add_internal_program(bench_${name} "${source}")
        target_compile_options(bench_${name} PRIVATE -O3)
        target_link_libraries(bench_${name} PRIVATE Threads::Threads)
    endforeach()
endif()

# ---------------------------------------------------------------- fuzzing
# fuzz/fuzz_<x>.c defines LLVMFuzzerTestOneInput. The program fuzz_<x> replays files
# through it via fuzz/replay_main.c (no fuzzer needed, so it also runs under qemu);
# fuzz_<x>_libfuzzer is the coverage-guided fuzzer. The glob fuzz_*.c never matches
# replay_main.c, and an empty fuzz/ simply defines nothing.
if(NIFF_BUILD_FUZZ)
    file(GLOB NIFF_FUZZ_SOURCES CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/fuzz/fuzz_*.c")
    set(NIFF_FUZZ_REPLAY_MAIN "${PROJECT_SOURCE_DIR}/fuzz/replay_main.c")
    if(NIFF_FUZZ_SOURCES AND NOT EXISTS "${NIFF_FUZZ_REPLAY_MAIN}")
        message(FATAL_ERROR "fuzz/ has fuzz targets but no replay_main.c")
    endif()

    set(NIFF_BUILD_LIBFUZZER OFF)
    if(NIFF_LIBFUZZER AND NIFF_FUZZ_SOURCES AND CMAKE_C_COMPILER_ID MATCHES "Clang")
        set(NIFF_BUILD_LIBFUZZER ON)
        # libFuzzer only sees coverage in code built with its instrumentation,
        # so the fuzzers get their own build of the library.
        set(NIFF_FUZZER_FLAGS -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
        add_library(niff_libfuzzer STATIC ${NIFF_SOURCES})
        target_include_directories(niff_libfuzzer
            PUBLIC "${PROJECT_SOURCE_DIR}/include" "${PROJECT_SOURCE_DIR}/src")
        target_compile_definitions(niff_libfuzzer PRIVATE NIFF_VERSION_STRING="${PROJECT_VERSION}")
        target_compile_options(niff_libfuzzer PRIVATE ${NIFF_FUZZER_FLAGS})
        target_link_libraries(niff_libfuzzer PUBLIC m)
        if(NIFF_HAVE_SPNG)
            target_compile_definitions(niff_libfuzzer PRIVATE NIFF_HAVE_SPNG=1)
            target_include_directories(niff_libfuzzer SYSTEM PRIVATE "${NIFF_SPNG_INCLUDE_DIR}")
            target_link_libraries(niff_libfuzzer PRIVATE "${NIFF_SPNG_LIBRARY}")
        endif()
    endif()

    foreach(source IN LISTS NIFF_FUZZ_SOURCES)
        get_filename_component(name "${source}" NAME_WE)
        niff_add_internal_program(${name} "${source}" "${NIFF_FUZZ_REPLAY_MAIN}")

        if(NIFF_BUILD_LIBFUZZER)
            add_executable(${name}_libfuzzer "${source}")
            target_compile_definitions(${name}_libfuzzer PRIVATE
                NIFF_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                NIFF_SHARED_DIR="${NIFF_SHARED_DIR}")
            target_compile_options(${name}_libfuzzer PRIVATE -fsanitize=fuzzer,address,undefined -fno-omit-frame-pointer)
            target_link_options(${name}_libfuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
            target_link_libraries(${name}_libfuzzer PRIVATE niff_libfuzzer)
        endif()

        set(corpus "${PROJECT_SOURCE_DIR}/fuzz/corpus/${name}")
        if(NIFF_BUILD_TESTS AND IS_DIRECTORY "${corpus}")
            add_test(NAME fuzz_replay_${name} COMMAND ${name} "${corpus}")
            set_tests_properties(fuzz_replay_${name} PROPERTIES TIMEOUT 600)
        endif()
    endforeach()
endif()

# ---------------------------------------------------------------- install
include(CMakePackageConfigHelpers)
set(NIFF_CMAKE_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/niff")

install(TARGETS niff EXPORT niffTargets
    ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}"
    LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}"
    RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
install(DIRECTORY "${PROJECT_SOURCE_DIR}/include/niff"
    DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}"
    FILES_MATCHING PATTERN "*.h")
if(TARGET niff_cli)
    install(TARGETS niff_cli RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
endif()
if(TARGET niff_import_helper)
    install(TARGETS niff_import_helper RUNTIME DESTINATION "${NIFF_IMPORT_HELPER_DIR}")
endif()

install(EXPORT niffTargets NAMESPACE niff:: DESTINATION "${NIFF_CMAKE_DIR}")
# What niffConfig.cmake must find before niffTargets.cmake: the libraries a static libniff
# passes on to its consumers (a shared one carries them itself), as this build was configured.
set(NIFF_CONFIG_NEEDS_SPNG OFF)
if(NIFF_HAVE_SPNG AND NOT BUILD_SHARED_LIBS)
    set(NIFF_CONFIG_NEEDS_SPNG ON)
endif()
configure_package_config_file(cmake/niffConfig.cmake.in
    "${PROJECT_BINARY_DIR}/niffConfig.cmake"
    INSTALL_DESTINATION "${NIFF_CMAKE_DIR}")
# Before 1.0 only the same minor version is promised to be compatible.
write_basic_package_version_file("${PROJECT_BINARY_DIR}/niffConfigVersion.cmake"
    COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/niffConfig.cmake" "${PROJECT_BINARY_DIR}/niffConfigVersion.cmake"
    DESTINATION "${NIFF_CMAKE_DIR}")

# pkg-config wants absolute paths; GNUInstallDirs may give relative or absolute ones.
foreach(dir LIBDIR INCLUDEDIR)
    if(IS_ABSOLUTE "${CMAKE_INSTALL_${dir}}")
        set(NIFF_PC_${dir} "${CMAKE_INSTALL_${dir}}")
    else()
        set(NIFF_PC_${dir} "\${prefix}/${CMAKE_INSTALL_${dir}}")
    endif()
endforeach()
# A static libniff needs libm on every link line; a shared one carries its own
# dependency on it, which only a static link (pkg-config --static) must name.
# With PNG export a static libniff needs libspng the same way: its module in Requires
# (Requires.private for a shared libniff), or -lspng where it has no module.
set(NIFF_PC_REQUIRES "")
set(NIFF_PC_REQUIRES_PRIVATE "")
if(BUILD_SHARED_LIBS)
    set(NIFF_PC_LIBS "-L\${libdir} -lniff")
    set(NIFF_PC_LIBS_PRIVATE "-lm${NIFF_PC_SPNG}")
    set(NIFF_PC_REQUIRES_PRIVATE "${NIFF_PC_SPNG_MODULE}")
else()
    set(NIFF_PC_LIBS "-L\${libdir} -lniff${NIFF_PC_SPNG} -lm")
    set(NIFF_PC_LIBS_PRIVATE "")
    set(NIFF_PC_REQUIRES "${NIFF_PC_SPNG_MODULE}")
endif()
# The prefix is the one the install goes to (cmake --install --prefix P may differ from
# CMAKE_INSTALL_PREFIX at configure time), so niff.pc is finished when it is installed.
set(NIFF_PC_PREFIX "@NIFF_PC_PREFIX@")
configure_file(niff.pc.in "${PROJECT_BINARY_DIR}/niff.pc.in" @ONLY)
install(CODE "set(NIFF_PC_PREFIX \"\${CMAKE_INSTALL_PREFIX}\")
    configure_file(\"${PROJECT_BINARY_DIR}/niff.pc.in\" \"${PROJECT_BINARY_DIR}/niff.pc\" @ONLY)")
install(FILES "${PROJECT_BINARY_DIR}/niff.pc" DESTINATION "${CMAKE_INSTALL_LIBDIR}/pkgconfig")
