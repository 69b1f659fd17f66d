// SPDX-License-Identifier: GPL-3.0-or-later
// The one source of the programs that build the tests' precompiled headers: CMake needs a
// source to compile a header for, and a program so that the header is built as position-
// independent executable code, like the tests that reuse it.
int main() { return 0; }
