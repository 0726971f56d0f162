// phongcalc: phongcalc's shaders drawn with plain WebGL 2, no three.js (`phongcalc demo --offline`
// and the browser cross-check). It sets the uniforms three.js would set for a RawShaderMaterial
// (modelViewMatrix, projectionMatrix, normalMatrix, isOrthographic) and builds the sphere as
// three.js's SphereGeometry does, so the same shaders draw the same pixels either way.
globalThis.PhongGL = (() => {
  // A program from the two shaders, as phongcalc writes them ("#version 300 es" first).
  function compile(gl, vertex, fragment) {
    const stage = (type, source) => {
      const shader = gl.createShader(type);
      gl.shaderSource(shader, source);
      gl.compileShader(shader);
      return shader;
    };
    const vs = stage(gl.VERTEX_SHADER, vertex), fs = stage(gl.FRAGMENT_SHADER, fragment);
    const program = gl.createProgram();
    gl.attachShader(program, vs);
    gl.attachShader(program, fs);
    gl.bindAttribLocation(program, 0, 'position');
    gl.bindAttribLocation(program, 1, 'normal');
    gl.linkProgram(program);
    let error = null;
    if (!gl.getProgramParameter(program, gl.LINK_STATUS)) {
      error = [gl.getShaderInfoLog(vs), gl.getShaderInfoLog(fs), gl.getProgramInfoLog(program)]
        .join(' ').trim() || 'the program did not link';
    }
    return { program, error };
  }

  // A mesh on the GPU: positions and normals (Float32Array, 3 per vertex), indices (Uint32Array).
  function mesh(gl, positions, normals, indices) {
    const vao = gl.createVertexArray();
    gl.bindVertexArray(vao);
    [positions, normals].forEach((data, location) => {
      gl.bindBuffer(gl.ARRAY_BUFFER, gl.createBuffer());
      gl.bufferData(gl.ARRAY_BUFFER, data, gl.STATIC_DRAW);
      gl.enableVertexAttribArray(location);
      gl.vertexAttribPointer(location, 3, gl.FLOAT, false, 0, 0);
    });
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, gl.createBuffer());
    gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, indices, gl.STATIC_DRAW);
    gl.bindVertexArray(null);
    return { vao, count: indices.length };
  }

  // three.js's SphereGeometry(radius, widthSegments, heightSegments), vertex for vertex.
  function sphere(radius, widthSegments, heightSegments) {
    const positions = [], normals = [], indices = [], grid = [];
    let index = 0;
    for (let iy = 0; iy <= heightSegments; iy++) {
      const row = [];
      const y = radius * Math.cos((iy / heightSegments) * Math.PI);
      const ring = Math.sqrt(radius * radius - y * y);
      for (let ix = 0; ix <= widthSegments; ix++) {
        const phi = (ix / widthSegments) * 2 * Math.PI;
        const p = [-ring * Math.cos(phi), y, ring * Math.sin(phi)];
        const length = Math.hypot(...p) || 1;
        positions.push(...p);
        normals.push(...p.map((x) => x / length));
        row.push(index++);
      }
      grid.push(row);
    }
    for (let iy = 0; iy < heightSegments; iy++) {
      for (let ix = 0; ix < widthSegments; ix++) {
        const a = grid[iy][ix + 1], b = grid[iy][ix], c = grid[iy + 1][ix], d = grid[iy + 1][ix + 1];
        if (iy !== 0) indices.push(a, b, d);
        if (iy !== heightSegments - 1) indices.push(b, c, d);
      }
    }
    return {
      positions: new Float32Array(positions),
      normals: new Float32Array(normals),
      indices: new Uint32Array(indices),
    };
  }

  // Projection matrices, column-major, as three.js's Matrix4.makeOrthographic / makePerspective.
  function orthographic(left, right, top, bottom, near, far) {
    const x = 2 / (right - left), y = 2 / (top - bottom);
    const a = -(right + left) / (right - left), b = -(top + bottom) / (top - bottom);
    const c = -2 / (far - near), d = -(far + near) / (far - near);
    return new Float32Array([x, 0, 0, 0, 0, y, 0, 0, 0, 0, c, 0, a, b, d, 1]);
  }
  function perspective(left, right, top, bottom, near, far) {
    const x = 2 * near / (right - left), y = 2 * near / (top - bottom);
    const a = (right + left) / (right - left), b = (top + bottom) / (top - bottom);
    const c = -(far + near) / (far - near), d = -2 * far * near / (far - near);
    return new Float32Array([x, 0, 0, 0, 0, y, 0, 0, a, b, c, -1, 0, 0, d, 0]);
  }

  // Draw objects ({mesh, offset: [x, y, z], scale}) with a program: the camera at the origin
  // looking along −z, so modelViewMatrix is the object's own placement and normalMatrix, the
  // inverse transpose of its 3×3 part, is I/scale. uniforms: {name: {value}} (a number or [x, y, z]).
  function draw(gl, program, uniforms, objects, projection, isOrthographic) {
    gl.enable(gl.DEPTH_TEST);
    gl.depthFunc(gl.LEQUAL);  // as three.js
    gl.enable(gl.CULL_FACE);  // three.js's FrontSide: counter-clockwise faces only
    gl.cullFace(gl.BACK);
    gl.useProgram(program);
    const at = (name) => gl.getUniformLocation(program, name);
    for (const [name, { value }] of Object.entries(uniforms)) {
      const where = at(name);
      if (where === null) continue;  // a uniform this program does not use
      if (Array.isArray(value)) gl.uniform3fv(where, value);
      else gl.uniform1f(where, value);
    }
    gl.uniform1i(at('isOrthographic'), isOrthographic ? 1 : 0);
    gl.uniformMatrix4fv(at('projectionMatrix'), false, projection);
    for (const { mesh, offset = [0, 0, 0], scale = 1 } of objects) {
      const s = scale, t = 1 / scale;
      gl.uniformMatrix4fv(at('modelViewMatrix'), false,
        new Float32Array([s, 0, 0, 0, 0, s, 0, 0, 0, 0, s, 0, ...offset, 1]));
      gl.uniformMatrix3fv(at('normalMatrix'), false, new Float32Array([t, 0, 0, 0, t, 0, 0, 0, t]));
      gl.bindVertexArray(mesh.vao);
      gl.drawElements(gl.TRIANGLES, mesh.count, gl.UNSIGNED_INT, 0);
    }
    gl.bindVertexArray(null);
  }

  // base64 → the bytes of a typed array (the page carries the teapot's arrays so).
  function bytes(text, Type) {
    const raw = atob(text), out = new Uint8Array(raw.length);
    for (let i = 0; i < raw.length; i++) out[i] = raw.charCodeAt(i);
    return new Type(out.buffer);
  }

  return { compile, mesh, sphere, orthographic, perspective, draw, bytes };
})();
