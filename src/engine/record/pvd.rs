//! Time-series index files that give ParaView the time of each snapshot: a `.pvd` collection
//! (VTK XML `Collection`, for XML files such as `.vtu`) and a `.vtk.series` file (ParaView's JSON
//! file-series format, ParaView ≥ 5.5, for legacy `.vtk` files, which a `.pvd` cannot name).
//! Times are printed in shortest round-trip form, so they read back to the same `f64` bits.

use std::fmt::Write;

/// One snapshot of a series: its simulated time (s) and its file name, relative to the index.
#[derive(Debug, Clone, PartialEq)]
pub struct SeriesEntry {
    /// Simulated time (s).
    pub time_s: f64,
    /// File name beside the index file.
    pub file: String,
}

/// `.pvd` text: one `DataSet` per entry with `timestep` = its time, in order.
pub fn pvd_collection(entries: &[SeriesEntry]) -> String {
    let mut s = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\" \
         byte_order=\"LittleEndian\" header_type=\"UInt64\">\n<Collection>\n",
    );
    for e in entries {
        let _ = writeln!(
            s,
            "<DataSet timestep=\"{}\" group=\"\" part=\"0\" file=\"{}\"/>",
            e.time_s,
            xml_attribute(&e.file)
        );
    }
    s.push_str("</Collection>\n</VTKFile>\n");
    s
}

/// `.vtk.series` text: `{"file-series-version": "1.0", "files": [{"name": …, "time": …}, …]}`.
pub fn file_series_json(entries: &[SeriesEntry]) -> String {
    let files: Vec<String> = entries
        .iter()
        .map(|e| {
            format!(
                "    {{ \"name\": \"{}\", \"time\": {} }}",
                json_string(&e.file),
                e.time_s
            )
        })
        .collect();
    format!(
        "{{\n  \"file-series-version\": \"1.0\",\n  \"files\": [\n{}\n  ]\n}}\n",
        files.join(",\n")
    )
}

fn xml_attribute(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('"', "&quot;")
}

fn json_string(s: &str) -> String {
    s.replace('\\', "\\\\").replace('"', "\\\"")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn entries() -> Vec<SeriesEntry> {
        vec![
            SeriesEntry {
                time_s: 0.1,
                file: "particles_000000.vtu".into(),
            },
            SeriesEntry {
                time_s: 1.0 / 3.0,
                file: "a\"b.vtu".into(),
            },
        ]
    }

    #[test]
    fn collection_lists_each_file_with_its_time() {
        let text = pvd_collection(&entries());
        assert!(text.contains(
            "<DataSet timestep=\"0.1\" group=\"\" part=\"0\" file=\"particles_000000.vtu\"/>"
        ));
        assert!(text.contains("timestep=\"0.3333333333333333\""));
        assert!(text.contains("file=\"a&quot;b.vtu\""));
        assert!(text.ends_with("</Collection>\n</VTKFile>\n"));
    }

    #[test]
    fn file_series_is_json_with_times() {
        let text = file_series_json(&entries());
        assert!(text.contains("{ \"name\": \"particles_000000.vtu\", \"time\": 0.1 },"));
        assert!(text.contains("{ \"name\": \"a\\\"b.vtu\", \"time\": 0.3333333333333333 }\n"));
        assert_eq!(file_series_json(&[]).matches('[').count(), 1);
    }
}
