#pragma once
// MBOBS_ADDRESS_SANITIZER: 1 when this file is compiled with AddressSanitizer, else 0. gcc
// defines __SANITIZE_ADDRESS__ under -fsanitize=address; clang does not, it answers
// __has_feature(address_sanitizer) instead. Tests that replace the allocator (interposed malloc,
// replaced operator new) must not do so there: ASan owns the heap.
#if defined(__SANITIZE_ADDRESS__)
#define MBOBS_ADDRESS_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define MBOBS_ADDRESS_SANITIZER 1
#endif
#endif
#ifndef MBOBS_ADDRESS_SANITIZER
#define MBOBS_ADDRESS_SANITIZER 0
#endif
