//! Labels that avoid each other: each goes to the first place around its marker where it
//! overprints no marker and no label placed before it.

/// The pixel boxes already taken by markers and labels, for placing the next label where it
/// overprints nothing.
#[derive(Default)]
pub struct LabelBoxes(Vec<(i32, i32, i32, i32)>);

impl LabelBoxes {
    pub fn push(&mut self, b: (i32, i32, i32, i32)) {
        self.0.push(b);
    }

    /// The area of `b` that overlaps the boxes taken.
    fn overlap(&self, b: (i32, i32, i32, i32)) -> i64 {
        self.0
            .iter()
            .map(|t| {
                let w = (b.2.min(t.2) - b.0.max(t.0)).max(0) as i64;
                let h = (b.3.min(t.3) - b.1.max(t.1)).max(0) as i64;
                w * h
            })
            .sum()
    }

    /// The offset (from the marker at pixel `at`) of the top-left corner of `label`'s box at
    /// `size` pixels: the first of eight places around the marker, then twice as far, that
    /// overlaps nothing taken, else the one that overlaps least. The box is then taken.
    pub fn place(&mut self, at: (i32, i32), label: &str, size: f64, radius: f64) -> (i32, i32) {
        // Sans-serif digits and brackets average about 0.6 em.
        let (w, h) = (
            (label.chars().count() as f64 * size * 0.6).ceil() as i32,
            size.ceil() as i32,
        );
        let mut best: Option<(i64, (i32, i32))> = None;
        for far in [1, 2] {
            let g = (radius.ceil() as i32 + 1) * far;
            let candidates = [
                (g, -g - h),
                (-g - w, -g - h),
                (g, g),
                (-g - w, g),
                (g, -h / 2),
                (-g - w, -h / 2),
                (-w / 2, -g - h),
                (-w / 2, g),
            ];
            for (dx, dy) in candidates {
                let b = (at.0 + dx, at.1 + dy, at.0 + dx + w, at.1 + dy + h);
                let overlap = self.overlap(b);
                if best.is_none_or(|(o, _)| overlap < o) {
                    best = Some((overlap, (dx, dy)));
                }
                if overlap == 0 {
                    break;
                }
            }
            if best.is_some_and(|(o, _)| o == 0) {
                break;
            }
        }
        let (_, (dx, dy)) = best.expect("eight candidates");
        self.push((at.0 + dx, at.1 + dy, at.0 + dx + w, at.1 + dy + h));
        (dx, dy)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_second_label_at_the_same_place_moves_aside() {
        let mut taken = LabelBoxes::default();
        taken.push((95, 95, 105, 105)); // a marker at (100, 100)
        let first = taken.place((100, 100), "3 [1,0,2]", 12.0, 5.0);
        let second = taken.place((100, 100), "4 [1,1,1]", 12.0, 5.0);
        assert_ne!(first, second);
        let (w, h) = ((9.0f64 * 12.0 * 0.6).ceil() as i32, 12);
        let boxes =
            [first, second].map(|(dx, dy)| (100 + dx, 100 + dy, 100 + dx + w, 100 + dy + h));
        let mut check = LabelBoxes::default();
        check.push(boxes[0]);
        assert_eq!(check.overlap(boxes[1]), 0);
    }
}
