#pragma once
// What every fuzz target shares. A target feeds one input to one reader:
// success and a kinema::Error are both clean outcomes; anything else escapes
// (another exception, a crash, a sanitizer report) and is a finding.
//
// Readers that take a path get the input through scratch_file: a file of that
// name in one scratch folder per process (made on first use, under $TMPDIR,
// removed at exit), rewritten for every input.
#include <cstddef>
#include <cstdint>
#include <string>

namespace kinema::fuzz {

// The scratch folder of this process.
const std::string& scratch_folder();

// Writes data to scratch_folder()/name and returns its path.
std::string scratch_file(const std::string& name, const std::uint8_t* data, std::size_t size);

// Copies a file of the repository (a path relative to its root) into the
// scratch folder, under its own name, once per process.
void copy_to_scratch(const std::string& repository_path);

}  // namespace kinema::fuzz
