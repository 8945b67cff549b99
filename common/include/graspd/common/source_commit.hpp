#pragma once
/// @file
/// The source commit a build was made from, for what a tool writes down about its output (the
/// data generator's manifest, the trainer's model card). Its own small library
/// (graspd_source_commit), regenerated at every build, so that a new commit relinks only the tools
/// that record it.

namespace graspd {

/// `git describe --always --dirty` of the source tree at build time; "unknown" outside git.
const char* source_commit();

}  // namespace graspd
