// Declarations every other file uses. The constants and the structs shared with the host are
// generated from Rust into the prelude above this file (src/gpu/shader.rs).

// The continuous state (model::state::ix). The shader's builds (src/gpu/shader.rs) for gears
// without a wing mode or fore-aft compliance hold only the first N_CORE_STATE variables, which
// keeps the stages and the dense output small; the others hold all of them.
// HAS_OPTIONAL_STATES says which.
alias State = array<f32, N_STATE>;

// An optional state variable (index N_CORE_STATE or more): 0 in a build without them. A function
// with the index as its argument, because a constant index past the array's end does not compile.
fn opt_state(y: State, i: u32) -> f32 {
    if i < N_STATE {
        return y[i];
    }
    return 0.0;
}

// Set an optional state variable; a build without them drops the value.
fn set_opt_state(y: ptr<function, State>, i: u32, v: f32) {
    if i < N_STATE {
        (*y)[i] = v;
    }
}
