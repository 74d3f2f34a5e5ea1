//! LZ4 frames (what MCAP's lz4 chunks hold) decompressed straight into
//! their output, through liblz4's frame API.
//!
//! The `lz4` crate's `Decoder` makes a context per frame (liblz4 then
//! allocates and zeroes its block buffers for every chunk), reads its input
//! through a small buffer (partial blocks are copied aside) and so decodes
//! into its own buffer and copies out. Played back flat out that was ~530
//! of the player's ~1,860 instructions per 100 B message (callgrind). Here
//! each thread keeps one context, the whole frame is the input and the
//! whole output is the destination, so blocks decode in place.

// The FFI boundary: the only unsafe code of this crate, each block with
// its reason.
#![allow(unsafe_code)]

use std::cell::RefCell;
use std::ffi::CStr;

use lz4::liblz4::{
    LZ4FDecompressionContext, LZ4F_createDecompressionContext, LZ4F_decompress,
    LZ4F_freeDecompressionContext, LZ4F_getErrorName, LZ4F_isError, LZ4F_VERSION,
};

/// A liblz4 decompression context, owned by one thread.
struct Context(LZ4FDecompressionContext);

impl Context {
    fn new() -> Result<Context, String> {
        let mut ctx = LZ4FDecompressionContext(std::ptr::null_mut());
        // SAFETY: liblz4 writes a fresh context into `ctx`; freed in Drop.
        let code = unsafe { LZ4F_createDecompressionContext(&mut ctx, LZ4F_VERSION) };
        check(code)?;
        Ok(Context(ctx))
    }
}

impl Drop for Context {
    fn drop(&mut self) {
        // SAFETY: made by LZ4F_createDecompressionContext, freed once.
        unsafe { LZ4F_freeDecompressionContext(self.0) };
    }
}

thread_local! {
    /// Reused frame after frame: a frame that ends resets it, one that
    /// fails drops it (its state is then unknown).
    static CONTEXT: RefCell<Option<Context>> = const { RefCell::new(None) };
}

fn check(code: usize) -> Result<usize, String> {
    // SAFETY: both take any value; the name is a static C string.
    if unsafe { LZ4F_isError(code) } == 0 {
        return Ok(code);
    }
    let name = unsafe { CStr::from_ptr(LZ4F_getErrorName(code)) };
    Err(name.to_string_lossy().into_owned())
}

/// Decompresses one LZ4 frame to exactly `size` bytes: a frame that ends
/// short, runs past `size` or is cut off is an error naming which.
pub(crate) fn decompress(data: &[u8], size: usize) -> Result<Vec<u8>, String> {
    let reused = CONTEXT.try_with(|slot| {
        let ctx = match slot.borrow_mut().take() {
            Some(ctx) => ctx,
            None => fresh()?,
        };
        let out = decode(&ctx, data, size)?;
        // Only a frame decoded to its end leaves the context reusable.
        *slot.borrow_mut() = Some(ctx);
        Ok(out)
    });
    // A thread whose locals are being torn down decodes with a context of
    // its own.
    reused.unwrap_or_else(|_| decode(&fresh()?, data, size))
}

fn fresh() -> Result<Context, String> {
    Context::new().map_err(|e| format!("lz4 decompression failed: {e}"))
}

fn decode(ctx: &Context, data: &[u8], size: usize) -> Result<Vec<u8>, String> {
    let mut out = Vec::<u8>::with_capacity(size);
    let (mut read, mut filled) = (0usize, 0usize);
    loop {
        let mut src_len = data.len() - read;
        let mut dst_len = size - filled;
        // SAFETY: the pointers and lengths describe the unread input and
        // the unwritten part of `out`'s capacity; liblz4 writes at most
        // `dst_len` bytes there and reports how many in `dst_len`.
        let hint = unsafe {
            LZ4F_decompress(
                ctx.0,
                out.as_mut_ptr().add(filled),
                &mut dst_len,
                data.as_ptr().add(read),
                &mut src_len,
                std::ptr::null(),
            )
        };
        let hint = check(hint).map_err(|e| format!("lz4 decompression failed: {e}"))?;
        read += src_len;
        filled += dst_len;
        // SAFETY: liblz4 initialised the first `filled` bytes.
        unsafe { out.set_len(filled) };
        if hint == 0 {
            return if filled == size {
                Ok(out)
            } else {
                Err(format!(
                    "it decompresses to {filled} bytes, not the {size} it claims"
                ))
            };
        }
        if src_len == 0 && dst_len == 0 {
            // No progress: the output is full and the frame goes on, or
            // the input ended inside the frame.
            return Err(if filled == size {
                format!("it decompresses to more than the {size} bytes it claims")
            } else {
                format!("the lz4 frame is cut off after {filled} of {size} bytes")
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Write;

    fn frame(data: &[u8], mode: lz4::BlockMode) -> Vec<u8> {
        let mut enc = lz4::EncoderBuilder::new()
            .block_size(lz4::BlockSize::Max64KB)
            .block_mode(mode)
            .build(Vec::new())
            .expect("encoder");
        enc.write_all(data).expect("compress");
        let (out, r) = enc.finish();
        r.expect("finish");
        out
    }

    fn sample(n: usize) -> Vec<u8> {
        (0..n)
            .map(|i| (i * 7 % 251) as u8 ^ (i / 1000) as u8)
            .collect()
    }

    #[test]
    fn frames_of_both_block_modes_decode_again_and_again() {
        for mode in [lz4::BlockMode::Linked, lz4::BlockMode::Independent] {
            for n in [0, 1, 1000, 300_000] {
                let data = sample(n);
                let z = frame(&data, mode.clone());
                assert_eq!(decompress(&z, n).expect("decodes"), data, "{n} bytes");
            }
        }
    }

    #[test]
    fn a_wrong_size_or_a_cut_frame_is_an_error_and_the_next_frame_decodes() {
        let data = sample(200_000);
        let z = frame(&data, lz4::BlockMode::Linked);
        let short = decompress(&z, data.len() + 1).expect_err("claims more");
        assert!(short.contains("not the 200001"), "{short}");
        let long = decompress(&z, data.len() - 1).expect_err("claims less");
        assert!(long.contains("more than"), "{long}");
        let cut = decompress(&z[..z.len() / 2], data.len()).expect_err("cut");
        assert!(cut.contains("cut off"), "{cut}");
        let garbage = decompress(b"not an lz4 frame", 10).expect_err("garbage");
        assert!(garbage.contains("lz4 decompression failed"), "{garbage}");
        assert_eq!(decompress(&z, data.len()).expect("decodes"), data);
    }
}
