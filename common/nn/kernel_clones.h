#pragma once
// Each kernel is cloned for these targets and dispatched by CPUID at load time. Sanitizer
// builds keep one plain version (ifunc resolvers run before their runtimes start).
#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define COPO_NO_TARGET_CLONES
#endif
#endif
#if defined(__x86_64__) && !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__) && \
    !defined(COPO_NO_TARGET_CLONES)
#define COPO_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define COPO_CLONES
#endif
