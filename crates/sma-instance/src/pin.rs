//! Keeps the FMU's library loaded once it has handed out a handle.
//!
//! An importer may unload the library between instances (dlclose, or
//! FreeLibrary on Windows) and load it again. Were the library really
//! unloaded, its registries (the live instances and FMU states) would
//! start over; an instance not freed before the unload would be lost with
//! its memory and its handle stale. So the library stays for the life of
//! the process:
//! - Linux: the `.so` is linked with `-z nodelete` (build.rs), and the
//!   loader ignores dlclose;
//! - macOS: dyld never unloads an image with thread-local variables, which
//!   the dylib has (`__thread_vars`, checked by `sma-actuator check-binary`);
//! - Windows: [`keep_loaded`] pins the DLL (`GetModuleHandleExW` with
//!   `GET_MODULE_HANDLE_EX_FLAG_PIN`) at the first handle handed out: the
//!   DLL, and its file, stay until the process exits.
//!
//! A handle from an earlier load of another copy (two extracted `.fmu`s)
//! is refused all the same: the registry's generations start at a number
//! drawn per load (see `super::registry`).

use std::sync::Once;

/// Pins the library on Windows the first time it is called (a no-op
/// elsewhere, and after the first call). A failed pin changes nothing but
/// that: the library may be unloaded as before.
pub fn keep_loaded() {
    static PINNED: Once = Once::new();
    PINNED.call_once(|| {
        #[cfg(windows)]
        let _ = windows::pin();
    });
}

#[cfg(windows)]
mod windows {
    use std::ffi::c_void;

    /// winbase.h / libloaderapi.h.
    const GET_MODULE_HANDLE_EX_FLAG_PIN: u32 = 0x1;
    const GET_MODULE_HANDLE_EX_FLAG_FROM_ADDRESS: u32 = 0x4;

    #[link(name = "kernel32")]
    extern "system" {
        fn GetModuleHandleExW(flags: u32, module_name: *const u16, module: *mut *mut c_void)
            -> i32;
    }

    /// Pins the module holding this function (the FMU's DLL; in a test
    /// executable linking the rlib, the executable); its handle, or `None`
    /// if Windows refused.
    pub fn pin() -> Option<*mut c_void> {
        let mut module = std::ptr::null_mut();
        // FROM_ADDRESS: the "name" is an address inside the module.
        let address = pin as fn() -> Option<*mut c_void> as *const u16;
        let flags = GET_MODULE_HANDLE_EX_FLAG_FROM_ADDRESS | GET_MODULE_HANDLE_EX_FLAG_PIN;
        // SAFETY: `address` lies in this module's code, `module` is a valid
        // out-pointer; the call takes no other memory.
        let ok = unsafe { GetModuleHandleExW(flags, address, &mut module) };
        (ok != 0 && !module.is_null()).then_some(module)
    }

    #[cfg(test)]
    mod tests {
        #[test]
        fn pinning_finds_the_module_and_is_idempotent() {
            let first = super::pin().expect("GetModuleHandleExW pins this module");
            assert_eq!(super::pin(), Some(first), "the same module, pinned again");
        }
    }
}
