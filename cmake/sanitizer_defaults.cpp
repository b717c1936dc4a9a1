// Default options of AddressSanitizer, UndefinedBehaviorSanitizer and LeakSanitizer for every
// executable of a sanitized build (TOTALSIM_SANITIZE or TOTALSIM_FUZZ). The runtimes call these
// hooks at start-up; ASAN_OPTIONS, UBSAN_OPTIONS and LSAN_OPTIONS still override them.

extern "C" {

// Stop at the first error, with an abort that ctest and libFuzzer both report as a failure.
const char* __asan_default_options() { return "detect_leaks=1:abort_on_error=1"; }

const char* __ubsan_default_options() { return "print_stacktrace=1:halt_on_error=1"; }

// Quiet about the suppressions it used: CLI tests read the child's stderr.
const char* __lsan_default_options() { return "print_suppressions=0"; }

// libOSMesa (Mesa 22, llvmpipe) keeps allocations past exit that it never frees; nothing of ours.
const char* __lsan_default_suppressions() { return "leak:libOSMesa.so\n"; }

}  // extern "C"
