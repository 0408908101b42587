# A night palette for the bundled ball (svgshade recolor, --palette): its paint's tones by moonlight.
"#e85d4a": {shadow: "#5a2a4a", shadow2: "#3a1a36", highlight: "#c9d4ff"}
