//! The Dynamixel Protocol 1.0 decoder.

use hexapod_dxl::protocol1::{self, Decoder, ErrorBits, Frame, MAX_PARAMS};

/// Protocol 1.0: the byte stream through both decoders (status and instruction), every
/// frame re-encoded and decoded again to itself; and the input read as (id, code, params)
/// must survive encode then decode unchanged.
pub fn protocol1(data: &[u8]) {
    for mut decoder in [Decoder::status(), Decoder::instruction()] {
        let mut frames = 0usize;
        for &b in data {
            decoder.push(b);
            while let Some(r) = decoder.poll() {
                if let Ok(f) = r {
                    frames += 1;
                    assert_reencodes(&f);
                }
            }
            assert!(decoder.buffered() <= protocol1::MAX_PACKET_LEN);
        }
        assert!(frames * protocol1::PACKET_OVERHEAD <= data.len());
    }
    if let [id, code, params @ ..] = data {
        let params = &params[..params.len().min(MAX_PARAMS)];
        let Ok(p) = protocol1::encode_status(*id, ErrorBits(*code), params) else {
            return;
        };
        let frames = decode_all(Decoder::instruction(), p.as_bytes());
        if *code & 0x80 == 0 {
            assert_eq!(frames.len(), 1, "{p:?}");
            let f = &frames[0];
            assert_eq!((f.id(), f.code(), f.params()), (*id, *code, params));
            assert_eq!(f.wire_len(), p.len());
        }
    }
}

/// A status frame encodes to bytes that decode back to it (an instruction frame, whose
/// code byte may have bit 7 set, goes through the instruction decoder).
fn assert_reencodes(f: &Frame) {
    let Ok(p) = protocol1::encode_status(f.id().min(protocol1::MAX_ID), f.error(), f.params())
    else {
        panic!("a decoded frame must re-encode: {f:?}");
    };
    let again = decode_all(Decoder::instruction(), p.as_bytes());
    assert_eq!(again.len(), 1, "{f:?} -> {p:?}");
    assert_eq!(again[0].id(), f.id().min(protocol1::MAX_ID));
    assert_eq!(again[0].params(), f.params());
    assert_eq!(again[0].code(), f.code());
    assert_eq!(p.len(), f.wire_len());
}

fn decode_all(mut d: Decoder, bytes: &[u8]) -> Vec<Frame> {
    let mut out = Vec::new();
    for &b in bytes {
        d.push(b);
        while let Some(r) = d.poll() {
            out.extend(r.ok());
        }
    }
    out
}
