//! libFuzzer entry point: every input goes through `touchdown_fuzz::parse_everything`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| touchdown_fuzz::parse_everything(data));
