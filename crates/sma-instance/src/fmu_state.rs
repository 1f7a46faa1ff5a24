//! FMU states: snapshots of an instance's model part, handed to the
//! importer as opaque pointers, and their byte form.
//!
//! Byte form (little endian), version 5 (version 2: the validity limits
//! moved into the parameters, `limit_action`, `limit_exceeded`, `terminated`;
//! version 3: Model Exchange keeps the relations of five event indicators,
//! the state limits among them, and the limits reported at the last event;
//! the solver's step ahead of the served point and the actuator's `steady`
//! flag, for integrating ahead; version 4: the solver's first step size
//! after its last restart, its guess for the next one; version 5: the form
//! of the constitutive law and its reference temperature):
//!
//! | bytes | content                                              |
//! |-------|------------------------------------------------------|
//! | 8     | magic `SMAFMUS\0`                                    |
//! | 4     | format version                                       |
//! | 8     | FNV-1a 64 of the GUID (a state of another interface is foreign) |
//! | 8     | payload length                                       |
//! | 8     | FNV-1a 64 of the payload                             |
//! | n     | payload: the snapshot as JSON                        |
//!
//! Every field is checked before the payload is parsed, so truncated,
//! garbage, bit-flipped or foreign bytes are an error, never a crash.

use super::machine::Flavour;
use super::machine::Mode;
use super::outcome::{Failure, Outcome};
use super::registry::{lock, Registry};
use super::simulation::Simulation;
use super::snapshot::{Snapshot, FORMAT as VERSION};
use super::types::Handle;

/// The first 8 bytes of a serialized FMI 2.0 state (an FMI 3.0 state
/// starts with `SMAFMU3\0`: [`Flavour::state_magic`]).
pub const MAGIC: [u8; 8] = *b"SMAFMUS\0";
/// The header's length in bytes: magic, version, GUID hash, payload length,
/// payload checksum (the payload starts here).
pub const HEADER: usize = 8 + 4 + 8 + 8 + 8;

/// A saved state as the importer holds it (behind a handle of [`STATES`]).
pub struct FmuState {
    sim: Simulation,
}

/// The live states, with the id of the instance that allocated them
/// (fmi2GetFMUstate, fmi2DeSerializeFMUstate). Only a handle in here is
/// ever used or freed, so a foreign or already freed pointer is an error,
/// never a dereference; fmi2FreeInstance frees the states its instance
/// still holds ([`free_all`]). Process-wide, because a state may be used
/// with (and freed through) another instance of this FMU.
static STATES: Registry<FmuState> = Registry::new(0x5AC5);

const NOT_LIVE: &str = "not a live FMU state of this FMU (foreign or already freed)";

/// Registers a snapshot for the importer (owned by the instance `owner`),
/// or refreshes the one at `reuse` (FMI lets the importer hand back a
/// previous state to be overwritten).
pub fn store(sim: &Simulation, reuse: Handle, owner: u64) -> Outcome<Handle> {
    if reuse.is_null() {
        return Ok(STATES.insert(FmuState { sim: sim.clone() }, owner));
    }
    with(reuse, |saved| *saved = sim.clone())?;
    Ok(reuse)
}

/// Runs `f` on the snapshot behind an importer's handle, if it is live.
pub fn with<R>(state: Handle, f: impl FnOnce(&mut Simulation) -> R) -> Outcome<R> {
    if state.is_null() {
        return Err(Failure::error("the FMU state is NULL"));
    }
    let shared = STATES.get(state).ok_or_else(|| Failure::error(NOT_LIVE))?;
    let mut saved = lock(&shared);
    Ok(f(&mut saved.sim))
}

/// Frees a state (NULL is a no-op); a handle that is not a live state of
/// this FMU is an error and is left alone.
pub fn free(state: Handle) -> Outcome {
    if state.is_null() || STATES.remove(state).is_some() {
        return Ok(());
    }
    Err(Failure::error(format!("{NOT_LIVE}: not freed")))
}

/// Frees every state the instance `owner` allocated and that is still live
/// (fmi2FreeInstance). Returns how many.
pub fn free_all(owner: u64) -> usize {
    STATES.remove_owned_by(owner)
}

/// The byte form of a snapshot.
pub fn serialize(sim: &Simulation, flavour: &Flavour) -> Vec<u8> {
    let payload = serde_json::to_vec(&Snapshot::of(sim)).expect("the snapshot is plain data");
    let mut out = Vec::with_capacity(HEADER + payload.len());
    out.extend_from_slice(&flavour.state_magic);
    out.extend_from_slice(&VERSION.to_le_bytes());
    out.extend_from_slice(&fnv1a(flavour.token.as_bytes()).to_le_bytes());
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(&fnv1a(&payload).to_le_bytes());
    out.extend_from_slice(&payload);
    out
}

/// A snapshot from its byte form; every way it can be wrong is an error.
pub fn deserialize(bytes: &[u8], flavour: &Flavour) -> Outcome<Simulation> {
    let fail = |why: String| {
        Err(Failure::error(format!(
            "cannot restore the FMU state: {why}"
        )))
    };
    if bytes.len() < HEADER {
        return fail(format!(
            "{} bytes is shorter than the {HEADER}-byte header",
            bytes.len()
        ));
    }
    if bytes[..8] != flavour.state_magic {
        return fail("not a serialized state of this FMU (bad magic)".into());
    }
    let version = u32::from_le_bytes(bytes[8..12].try_into().expect("4 bytes"));
    if version != VERSION {
        return fail(format!(
            "format version {version}, this FMU reads version {VERSION} only (a state saved by \
             another version of this FMU is not converted; save it again with this one)"
        ));
    }
    if word(bytes, 12) != fnv1a(flavour.token.as_bytes()) {
        let (name, token) = (flavour.token_name, flavour.token);
        return fail(format!(
            "saved by an FMU with another interface ({name} is not {token})"
        ));
    }
    let payload = &bytes[HEADER..];
    let declared = word(bytes, 20);
    if declared != payload.len() as u64 {
        return fail(format!(
            "payload of {} bytes, the header says {declared}",
            payload.len()
        ));
    }
    if word(bytes, 28) != fnv1a(payload) {
        return fail("checksum mismatch: the bytes are corrupted".into());
    }
    let snapshot: Snapshot = match serde_json::from_slice(payload) {
        Ok(snapshot) => snapshot,
        Err(e) => return fail(format!("undecodable payload: {e}")),
    };
    let sim = match snapshot.restore() {
        Ok(sim) => sim,
        Err(why) => return fail(why),
    };
    if !consistent(&sim) {
        return fail("inconsistent snapshot".into());
    }
    if let Err(why) = sim.check_restored() {
        return fail(why);
    }
    Ok(sim)
}

/// A model exists exactly in the states after initialization.
fn consistent(sim: &Simulation) -> bool {
    match sim.mode {
        Mode::Instantiated | Mode::InitializationMode => sim.actuator.is_none(),
        Mode::StepComplete | Mode::StepFailed => sim.actuator.is_some() && sim.exchange.is_none(),
        // Event Mode is Co-Simulation's too (FMI 3.0, eventModeUsed).
        Mode::EventMode => sim.actuator.is_some(),
        Mode::ContinuousTimeMode => sim.actuator.is_some() && sim.exchange.is_some(),
        Mode::Terminated => sim.actuator.is_some(),
        Mode::Error => true,
        Mode::StepInProgress | Mode::StepCanceled | Mode::Fatal => false,
    }
}

fn word(bytes: &[u8], at: usize) -> u64 {
    u64::from_le_bytes(bytes[at..at + 8].try_into().expect("8 bytes"))
}

/// FNV-1a, 64 bit: a checksum against accidents, not an adversary (the
/// GUID hash and the payload checksum of the header).
pub fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn flavour(magic: &[u8; 8], token: &'static str) -> Flavour {
        Flavour {
            token_name: "fmuGUID",
            token,
            state_magic: *magic,
            wording: |m| std::borrow::Cow::Borrowed(m),
        }
    }

    #[test]
    fn round_trip_and_rejections() {
        let two = flavour(&MAGIC, crate::GUID);
        let sim = Simulation::start();
        let bytes = serialize(&sim, &two);
        assert_eq!(deserialize(&bytes, &two).unwrap(), sim);
        assert!(deserialize(&bytes[..HEADER - 1], &two).is_err());
        assert!(deserialize(&bytes[..bytes.len() - 1], &two).is_err());
        for i in 0..bytes.len() {
            let mut flipped = bytes.clone();
            flipped[i] ^= 0x10;
            assert!(deserialize(&flipped, &two).is_err(), "flip at byte {i}");
        }
    }

    #[test]
    fn a_state_of_the_other_version_is_refused() {
        let two = flavour(&MAGIC, crate::GUID);
        let three = flavour(b"SMAFMU3\0", crate::INSTANTIATION_TOKEN);
        let bytes = serialize(&Simulation::start(), &three);
        assert!(deserialize(&bytes, &three).is_ok());
        let why = deserialize(&bytes, &two).unwrap_err().message;
        assert!(why.contains("bad magic"), "{why}");
        let mut relabelled = bytes.clone();
        relabelled[..8].copy_from_slice(&MAGIC);
        let why = deserialize(&relabelled, &two).unwrap_err().message;
        assert!(why.contains("another interface"), "{why}");
    }
}
