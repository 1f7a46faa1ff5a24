/* TEST-ONLY shim: bcryptprimitives.dll with the one function Rust's std
 * imports from it on Windows, ProcessPrng, over RtlGenRandom
 * (advapi32!SystemFunction036).
 *
 * Why: Debian 12's wine 8 has no bcryptprimitives.dll, so a Rust-built
 * Windows DLL or test executable fails to load under it. Every Windows 10+
 * has the real one. Placed beside the executable wine runs, this lets the
 * win64 FMU binary and the Rust test binaries run under wine.
 *
 * It must never go into the .fmu: the FMU imports the system's DLL.
 *
 *   x86_64-w64-mingw32-gcc -shared -O2 -o bcryptprimitives.dll \
 *       tests/c/processprng_shim.c -ladvapi32 */
#include <windows.h>

/* advapi32's RtlGenRandom, exported under this name. */
BOOLEAN WINAPI SystemFunction036(PVOID buffer, ULONG length);

/* Fills `data` with `size` random bytes; like the real one, always TRUE
 * (it aborts instead of failing, here: the process is ended). */
__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T size) {
    while (size > 0) {
        ULONG chunk = size > 0x10000000 ? 0x10000000 : (ULONG)size;
        if (!SystemFunction036(data, chunk)) ExitProcess(3);
        data += chunk;
        size -= chunk;
    }
    return TRUE;
}
