/**
 * The top view's axis labels: which centimetre values to label and where, and the labels as text
 * elements over the canvas (real text: sharp at any zoom, sized with the page's type, measurable
 * by a test, and never drawn over by the arm or the ink).
 *
 * Labels run along the bottom edge (x) and the left edge (y), every 1, 2, 5, 10, 20, 50 or 100 cm:
 * the shortest step long enough at this scale, so two labels are never closer than
 * the widest label plus a gap. Pure placement (`placeAxisLabels`) is separate from the DOM.
 */

/** The cm -> px mapping of a view: px = cx + x scale, py = cy - y scale (CSS px). */
export interface ViewFrame {
  readonly width: number;
  readonly height: number;
  readonly cx: number;
  readonly cy: number;
  /** px per cm. */
  readonly scale: number;
}

export interface AxisLabel {
  readonly axis: 'x' | 'y';
  /** The value labelled, cm. */
  readonly value: number;
  /** Where the label's anchor is (CSS px): x labels are centred on px with their foot at py; y
   *  labels start at px, centred on py. */
  readonly px: number;
  readonly py: number;
}

/**
 * The smallest of 1, 2, 5, 10, 20, 50, 100 cm whose length at this scale (px per cm) is at least
 * minPx (1 and 2 cm when the view is zoomed in, to the writing area say).
 */
export function labelStep(pxPerCm: number, minPx: number): number {
  for (const step of [1, 2, 5, 10, 20, 50]) if (step * pxPerCm >= minPx) return step;
  return 100;
}

/**
 * The labels to show. `fontPx` is the label's type size and `widestPx` the width of the widest
 * label text (e.g. "-20"), both CSS px. The bottom-left corner is left to neither axis, and the
 * bottom row of y is kept clear of the x labels.
 */
export function placeAxisLabels(f: ViewFrame, fontPx: number, widestPx: number): AxisLabel[] {
  const out: AxisLabel[] = [];
  const s = f.scale;
  if (!(s > 0) || !Number.isFinite(f.cx) || !Number.isFinite(f.cy)) return out;
  const xMin = -f.cx / s,
    xMax = (f.width - f.cx) / s;
  const yMin = (f.cy - f.height) / s,
    yMax = f.cy / s;
  const xStep = labelStep(s, widestPx + fontPx);
  const yStep = labelStep(s, fontPx * 1.8);
  const foot = f.height - 4;
  for (let x = Math.ceil(xMin / xStep) * xStep; x <= xMax; x += xStep) {
    const px = f.cx + x * s;
    // Clear of the y labels' column on the left, whole on the right.
    if (px - widestPx / 2 > widestPx + 10 && px + widestPx / 2 < f.width - 2)
      out.push({ axis: 'x', value: x, px, py: foot });
  }
  for (let y = Math.ceil(yMin / yStep) * yStep; y <= yMax; y += yStep) {
    const py = f.cy - y * s;
    // Whole at the top, above the x labels' row at the bottom.
    if (py - fontPx * 0.75 > 0 && py + fontPx * 0.75 < foot - fontPx * 1.4)
      out.push({ axis: 'y', value: y, px: 4, py });
  }
  return out;
}

/** Axis labels as text elements in a layer over the view's canvas (aria-hidden: decoration). */
export class AxisLabelLayer {
  readonly element: HTMLDivElement;
  private readonly measurer = document.createElement('canvas').getContext('2d');
  private key = '';

  constructor(host: HTMLElement) {
    this.element = document.createElement('div');
    this.element.className = 'axis-labels';
    this.element.setAttribute('aria-hidden', 'true');
    host.appendChild(this.element);
  }

  /** Lay the labels out for this frame, at this type size; does nothing when neither changed. */
  update(f: ViewFrame, fontPx: number): void {
    const key = [f.width, f.height, f.cx, f.cy, f.scale, fontPx].map((v) => v.toFixed(2)).join();
    if (key === this.key) return;
    this.key = key;
    const font = `${fontPx}px system-ui, sans-serif`;
    let widest = fontPx * 1.8;
    if (this.measurer) {
      this.measurer.font = font;
      const ends = [-f.cx / f.scale, (f.width - f.cx) / f.scale, (f.cy - f.height) / f.scale, f.cy / f.scale];
      widest = Math.max(...ends.map((v) => this.measurer!.measureText(String(Math.round(v))).width));
    }
    const spans = placeAxisLabels(f, fontPx, widest).map((l) => {
      const span = document.createElement('span');
      span.className = `axis-label axis-${l.axis}`;
      span.textContent = String(l.value);
      span.style.fontSize = `${fontPx}px`;
      span.style.left = `${l.px}px`;
      span.style.top = `${l.py}px`;
      return span;
    });
    const unit = document.createElement('span');
    unit.className = 'axis-label axis-unit';
    unit.textContent = 'x, y in cm';
    unit.style.fontSize = `${fontPx}px`;
    unit.style.right = '6px';
    unit.style.top = `${f.height - 6 - fontPx * 1.4}px`;
    this.element.replaceChildren(...spans, unit);
  }
}
