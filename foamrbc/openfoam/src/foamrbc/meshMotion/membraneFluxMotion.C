#include "membraneFluxMotion.H"
#include "fluidMeshMotion.H"

Foam::membraneFluxMotion::membraneFluxMotion
(
    const membraneCellVolumes& cells,
    const membraneSolid& solid,
    const pointField& initialPoints,
    label nModes,
    bool keepCells
)
:
    cells_(cells),
    keepCells_(keepCells),
    wedgeFactor_(0),
    momentScale_(0)
{
    const fvMesh& mesh = cells.mesh();
    const pointField& points = mesh.points();
    List<vector2D> m(points.size());
    forAll(points, i) m[i] = fluidMeshMotion::meridian(points[i]);
    // the modes' arc lengths and the tolerance's scale from the initial
    // mesh, so that a restarted run constrains what the uninterrupted did
    List<vector2D> m0(initialPoints.size());
    forAll(initialPoints, i) m0[i] = fluidMeshMotion::meridian(initialPoints[i]);

    bitSet isOuter(mesh.nFaces());
    for (label k = 0; k < solid.nRedCells(); ++k)
    {
        isOuter.set(solid.outerFaces(k));
    }

    DynamicList<Pair<label>> edges;
    DynamicList<label> faces;
    DynamicList<scalar> signs;
    scalar volume = 0, moment = 0, initialMoment = 0;
    forAll(cells.polygons(), c)
    {
        const labelList& poly = cells.polygons()[c];
        const label celli = cells.cells()[c];
        volume += mesh.V()[celli];
        moment += membraneCellVolumes::moment(poly, m);
        initialMoment += membraneCellVolumes::moment(poly, m0);

        forAll(poly, i)
        {
            const label p = poly[i], q = poly[poly.fcIndex(i)];
            for (const label facei : mesh.cells()[celli])
            {
                // the edge's side face (the wedge faces through p and q are
                // boundary faces), if the membrane meets the plasma there
                const face& f = mesh.faces()[facei];
                if (!mesh.isInternalFace(facei) || !f.found(p) || !f.found(q)) continue;
                if (!isOuter.test(facei)) break;

                const vector& Cf = mesh.faceCentres()[facei];
                const vector& Sf = mesh.faceAreas()[facei];
                const scalar rc = Foam::sqrt(sqr(Cf.y()) + sqr(Cf.z()));
                const vector2D normal(Sf.x(), (Sf.y()*Cf.y() + Sf.z()*Cf.z())/max(rc, VSMALL));
                const vector2D t(m[q] - m[p]);
                edges.append(Pair<label>(p, q));
                faces.append(facei);
                signs.append((vector2D(-t.y(), t.x()) & normal) > 0 ? 1 : -1);
                break;
            }
        }
    }
    edges_.transfer(edges);
    faces_.transfer(faces);
    signs_.transfer(signs);

    if (nModes < 1)
    {
        FatalErrorInFunction
            << "RBC membraneFluxModes = " << nModes
            << ": the number of smooth modes of the outer surface that follow the"
            << " fluxes must be >= 1" << exit(FatalError);
    }
    // Each red cell's outer surface is a chain of edges from the axis to
    // the axis: walk it from an end, and weigh its edges by the modes
    // cos(k pi s), s the arc length to the edge's middle over the chain's
    List<DynamicList<label>> pointEdges(points.size());
    forAll(edges_, e)
    {
        pointEdges[edges_[e].first()].append(e);
        pointEdges[edges_[e].second()].append(e);
    }
    bitSet visited(edges_.size());
    DynamicList<labelList> modeEdges;
    DynamicList<scalarField> modeWeights;
    auto walk = [&](label e, label from)
    {
        DynamicList<label> chain;
        DynamicList<scalar> arc;
        scalar length = 0;
        while (e >= 0 && !visited.test(e))
        {
            visited.set(e);
            const label to = edges_[e].first() == from ? edges_[e].second() : edges_[e].first();
            const scalar l = mag(m0[to] - m0[from]);
            chain.append(e);
            arc.append(length + 0.5*l);
            length += l;
            label next = -1;
            for (const label f : pointEdges[to])
            {
                if (!visited.test(f)) next = f;
            }
            from = to;
            e = next;
        }
        for (label k = 0; k < min(nModes, chain.size()); ++k)
        {
            scalarField w(chain.size());
            forAll(chain, i)
            {
                w[i] = Foam::cos(k*constant::mathematical::pi*arc[i]/length);
            }
            modeEdges.append(chain);
            modeWeights.append(w);
        }
    };
    forAll(pointEdges, p)
    {
        if (pointEdges[p].size() == 1 && !visited.test(pointEdges[p][0]))
        {
            walk(pointEdges[p][0], p);
        }
    }
    forAll(edges_, e)
    {
        if (!visited.test(e)) walk(e, edges_[e].first());   // a closed surface
    }
    modeEdges_.transfer(modeEdges);
    modeWeights_.transfer(modeWeights);
    if (cells.polygons().size())
    {
        wedgeFactor_ = volume/moment;
        momentScale_ = initialMoment/cells.polygons().size();
    }
}


Foam::scalar Foam::membraneFluxMotion::apply
(
    pointField& x,
    const pointField& x0,
    const surfaceScalarField& phi,
    scalar dt,
    bool keepCells,
    const fluidMeshMotion& motion,
    scalar& cellVolumeError
) const
{
    cellVolumeError = 0;
    const List<labelList>& polygons = cells_.polygons();
    if (polygons.empty()) return 0;

    // Rows: the outer surface's modes of swept volume minus flux, then the
    // cells' volumes. A face acts on (q, p) of the quadrilateral p0 q0 q p
    // it sweeps; a mode's row lists its faces one after the other.
    const label nModeRows = modeEdges_.size();
    const label nRows = nModeRows + (keepCells ? polygons.size() : 0);
    List<labelList> rowPoints(nRows);
    scalarField target(nRows, Zero);
    scalarField faceTarget(edges_.size());
    forAll(edges_, e)
    {
        faceTarget[e] = signs_[e]*phi[faces_[e]]*dt/wedgeFactor_;
    }
    forAll(modeEdges_, row)
    {
        const labelList& es = modeEdges_[row];
        rowPoints[row].setSize(2*es.size());
        forAll(es, i)
        {
            rowPoints[row][2*i] = edges_[es[i]].second();
            rowPoints[row][2*i + 1] = edges_[es[i]].first();
            target[row] += modeWeights_[row][i]*faceTarget[es[i]];
        }
    }
    for (label c = 0; nModeRows + c < nRows; ++c)
    {
        rowPoints[nModeRows + c] = polygons[c];
        target[nModeRows + c] = cells_.initialMoments()[c];
    }

    List<vector2D> m(x.size()), m0(x0.size());
    for (const labelList& poly : polygons)
    {
        for (const label p : poly)
        {
            m[p] = fluidMeshMotion::meridian(x[p]);
            m0[p] = fluidMeshMotion::meridian(x0[p]);
        }
    }
    const scalar rTol = 1e-9*cells_.mesh().bounds().mag();

    const labelList corners(identity(4));
    List<vector2D> quad(4);
    List<List<vector2D>> gradient(nRows);
    scalarField residual(nRows);
    // residuals and gradients at m; the largest face, mode and cell errors
    auto linearise = [&](scalar& faceError, scalar& modeError, scalar& cellError)
    {
        faceError = 0;
        modeError = 0;
        cellError = 0;
        for (label row = 0; row < nRows; ++row)
        {
            List<vector2D>& g = gradient[row];
            const labelList& pts = rowPoints[row];
            g.setSize(pts.size());
            if (row < nModeRows)
            {
                residual[row] = -target[row];
                const scalarField& w = modeWeights_[row];
                for (label i = 0; i < pts.size(); i += 2)
                {
                    const label q = pts[i], p = pts[i + 1];
                    quad[0] = m0[p]; quad[1] = m0[q]; quad[2] = m[q]; quad[3] = m[p];
                    const scalar swept = membraneCellVolumes::moment(corners, quad);
                    residual[row] += w[i/2]*swept;
                    g[i] = w[i/2]*membraneCellVolumes::momentGradient(quad[1], quad[2], quad[3]);
                    g[i + 1] = w[i/2]*membraneCellVolumes::momentGradient(quad[2], quad[3], quad[0]);
                    faceError = max(faceError, mag(swept - faceTarget[modeEdges_[row][i/2]]));
                }
                modeError = max(modeError, mag(residual[row]));
            }
            else
            {
                residual[row] = membraneCellVolumes::moment(pts, m) - target[row];
                forAll(pts, i)
                {
                    g[i] = membraneCellVolumes::momentGradient
                    (
                        m[pts[pts.rcIndex(i)]], m[pts[i]], m[pts[pts.fcIndex(i)]]
                    );
                }
                cellError = max(cellError, mag(residual[row]/target[row]));
            }
            forAll(pts, i)
            {
                if (m0[pts[i]].y() < rTol) g[i].y() = 0;
            }
        }
    };

    // delta = J^T y on the membrane points, and J delta
    List<vector2D> delta(m.size(), Zero);
    auto applyJt = [&](const scalarField& y)
    {
        for (const labelList& pts : rowPoints)
        {
            for (const label p : pts) delta[p] = Zero;
        }
        for (label row = 0; row < nRows; ++row)
        {
            forAll(rowPoints[row], i)
            {
                delta[rowPoints[row][i]] += y[row]*gradient[row][i];
            }
        }
    };
    auto applyJJt = [&](const scalarField& y, scalarField& out)
    {
        applyJt(y);
        for (label row = 0; row < nRows; ++row)
        {
            out[row] = 0;
            forAll(rowPoints[row], i)
            {
                out[row] += gradient[row][i] & delta[rowPoints[row][i]];
            }
        }
    };

    // Cell rows are relative, face rows absolute: scale both to the moment
    // of a membrane cell for the convergence test
    auto worstScaled = [&](scalar modeError, scalar cellError)
    {
        return max(modeError/momentScale_, cellError);
    };
    scalar faceError, modeError, cellError;
    linearise(faceError, modeError, cellError);
    const scalar firstFaceError = faceError/momentScale_;
    cellVolumeError = cellError;

    // Gauss-Newton: each linear step is the smallest move that meets the
    // linearised constraints, by conjugate gradients on J J^T y = -residual
    // (sparse: rows couple through shared points; Jacobi preconditioner)
    const scalar tolerance = 1e-10;
    scalarField y(nRows), r(nRows), z(nRows), d(nRows), Ad(nRows), diagonal(nRows);
    for (label newton = 0; newton < 10 && worstScaled(modeError, cellError) > tolerance; ++newton)
    {
        for (label row = 0; row < nRows; ++row)
        {
            diagonal[row] = 0;
            for (const vector2D& g : gradient[row]) diagonal[row] += magSqr(g);
            diagonal[row] = max(diagonal[row], VSMALL);
        }
        y = 0;
        r = -residual;
        z = r/diagonal;
        d = z;
        scalar rz = sum(r*z);
        // to well below the tolerance, or to round-off
        const scalar stop = max(1e-3*tolerance*momentScale_, 1e-13*max(mag(r)));
        for (label iter = 0; iter < 5000 && max(mag(r)) > stop; ++iter)
        {
            applyJJt(d, Ad);
            const scalar dAd = sum(d*Ad);
            // converged to round-off, or J J^T singular along d
            if (!(dAd > 0) || !(rz > 0)) break;
            const scalar alpha = rz/dAd;
            y += alpha*d;
            r -= alpha*Ad;
            z = r/diagonal;
            const scalar rzNew = sum(r*z);
            d = z + (rzNew/rz)*d;
            rz = rzNew;
        }
        applyJt(y);
        for (const labelList& poly : polygons)
        {
            for (const label p : poly)
            {
                m[p] += delta[p];
                delta[p] = Zero;   // a point of several polygons moves once
            }
        }
        linearise(faceError, modeError, cellError);
    }
    if (worstScaled(modeError, cellError) > 1e-6)
    {
        WarningInFunction
            << "membrane flux projection stopped at a mode error of "
            << modeError/momentScale_ << " and a cell volume error of " << cellError
            << " (tolerance " << tolerance << ")" << endl;
    }

    for (const labelList& poly : polygons)
    {
        for (const label p : poly)
        {
            x[p] = motion.onWedge(p, m[p].x(), m[p].y());
        }
    }
    cells_.alignTwins(x, motion);
    return firstFaceError;
}
