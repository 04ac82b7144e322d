//! A NumPy `.npz` file (a zip of `.npy` arrays, format 1.0, little-endian float64), the
//! exchange format with the Python renderers (`numpy.load`).

use std::io::{Seek, Write};

/// One array: name, shape and row-major data.
pub struct Array<'a> {
    pub name: &'a str,
    pub shape: Vec<usize>,
    pub data: &'a [f64],
}

/// The `.npy` bytes of an array (format version 1.0).
pub fn npy(shape: &[usize], data: &[f64]) -> Vec<u8> {
    assert_eq!(shape.iter().product::<usize>(), data.len(), "shape and data disagree");
    let dims: Vec<String> = shape.iter().map(usize::to_string).collect();
    let shape = if dims.len() == 1 { format!("({},)", dims[0]) } else { format!("({})", dims.join(", ")) };
    let mut header = format!("{{'descr': '<f8', 'fortran_order': False, 'shape': {shape}, }}");
    // magic (6) + version (2) + header length (2) + header + '\n', padded to 64 bytes
    let total = 10 + header.len() + 1;
    header.push_str(&" ".repeat((64 - total % 64) % 64));
    header.push('\n');
    let mut out = Vec::with_capacity(10 + header.len() + 8 * data.len());
    out.extend_from_slice(b"\x93NUMPY\x01\x00");
    out.extend_from_slice(&(header.len() as u16).to_le_bytes());
    out.extend_from_slice(header.as_bytes());
    for v in data {
        out.extend_from_slice(&v.to_le_bytes());
    }
    out
}

/// Write the arrays as an `.npz` (deflated) to `w`.
pub fn write<W: Write + Seek>(w: W, arrays: &[Array]) -> Result<(), String> {
    let mut zip = zip::ZipWriter::new(w);
    let options = zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    for a in arrays {
        zip.start_file(format!("{}.npy", a.name), options).map_err(|e| e.to_string())?;
        zip.write_all(&npy(&a.shape, a.data)).map_err(|e| e.to_string())?;
    }
    zip.finish().map_err(|e| e.to_string())?;
    Ok(())
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_header_is_padded_to_64_bytes_and_ends_the_line() {
        let b = super::npy(&[2, 3], &[0.0; 6]);
        let len = u16::from_le_bytes([b[8], b[9]]) as usize;
        assert_eq!((10 + len) % 64, 0);
        assert_eq!(b[10 + len - 1], b'\n');
        assert_eq!(b.len(), 10 + len + 48);
        assert!(String::from_utf8_lossy(&b[10..10 + len]).contains("'shape': (2, 3)"));
        assert!(String::from_utf8_lossy(&super::npy(&[4], &[0.0; 4])).contains("'shape': (4,)"));
    }
}
