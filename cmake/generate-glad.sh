#!/usr/bin/env bash
# Regenerates the committed glad2 OpenGL loader in src/render/gl/glad/.
#
# Why a generated loader at all: libOSMesa does not export the direct-state-access entry points
# (165 of the 653 GL 4.5 core functions in Mesa 22.3), so every GL function must be fetched
# through the context's getProcAddress (OSMesaGetProcAddress, eglGetProcAddress,
# QOpenGLContext::getProcAddress). The output is committed so that builds need no Python and no
# network; this script only documents and
# reproduces it.
#
# Pinned:   glad2 == 2.0.8  (with Jinja2 == 3.1.6, MarkupSafe == 3.0.4, which render its templates)
# Command:  glad --quiet --reproducible --api gl:core=4.5 \
#             --extensions GL_ARB_bindless_texture,GL_ARB_gpu_shader_int64,GL_ARB_sparse_texture,\
#                          GL_ARB_texture_filter_anisotropic,GL_ATI_meminfo,GL_KHR_debug,GL_NVX_gpu_memory_info \
#             --out-path src/render/gl/glad c
#
# --reproducible uses the Khronos XML bundled with the pinned glad2 (no download, no time stamp),
# so the same version gives byte-identical files. No --loader: the caller always supplies the
# getProcAddress of its context (mvr::gl::loadGl), glad must never dlopen a libGL by itself.
# The extension list is short on purpose: the header stays small and optional features
# (bindless, sparse, memory-info queries on NVIDIA/AMD) can be probed with GLAD_GL_<ext>.
#
# Usage: bash cmake/generate-glad.sh   (needs python3 with venv and access to PyPI)
set -euo pipefail

GLAD_VERSION=2.0.8
JINJA2_VERSION=3.1.6
MARKUPSAFE_VERSION=3.0.4
EXTENSIONS=GL_ARB_bindless_texture,GL_ARB_gpu_shader_int64,GL_ARB_sparse_texture,GL_ARB_texture_filter_anisotropic,GL_ATI_meminfo,GL_KHR_debug,GL_NVX_gpu_memory_info

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="$repo/src/render/gl/glad"
# The venv is throw-away and lives outside the repository.
venv="$(mktemp -d "${TMPDIR:-/tmp}/mvr-glad-venv.XXXXXX")"
trap 'rm -rf "$venv"' EXIT

python3 -m venv "$venv"
"$venv/bin/pip" install --quiet --disable-pip-version-check \
  "glad2==$GLAD_VERSION" "Jinja2==$JINJA2_VERSION" "MarkupSafe==$MARKUPSAFE_VERSION"

rm -rf "$out"
"$venv/bin/glad" --quiet --reproducible --api gl:core=4.5 --extensions "$EXTENSIONS" --out-path "$out" c
echo "glad $GLAD_VERSION loader written to ${out#"$repo"/}:"
(cd "$out" && find . -type f | sort)
