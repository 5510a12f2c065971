// Fields of fracpipeDarcyFoam. Every field is read from the start time folder, so a
// restart from any time folder (startFrom latestTime) picks up edited p, K or porosity.

Info<< "Reading field p (pressure, Pa)\n" << endl;
volScalarField p
(
    IOobject("p", runTime.timeName(), mesh, IOobject::MUST_READ, IOobject::AUTO_WRITE),
    mesh
);

Info<< "Reading field K (diagonal permeability (kx ky kz), m^2)\n" << endl;
volVectorField K
(
    IOobject("K", runTime.timeName(), mesh, IOobject::MUST_READ, IOobject::AUTO_WRITE),
    mesh
);
// In parallel the processor patches of K then hold the neighbouring processor's cell
// values (the faces' other side, needed for Tf); elsewhere zeroGradient, as read.
K.correctBoundaryConditions();

Info<< "Reading field porosity\n" << endl;
volScalarField porosity
(
    IOobject
    (
        "porosity", runTime.timeName(), mesh, IOobject::MUST_READ, IOobject::AUTO_WRITE
    ),
    mesh
);

Info<< "Reading transportProperties (mu in Pa s, ct in 1/Pa)\n" << endl;
IOdictionary transportProperties
(
    IOobject
    (
        "transportProperties", runTime.constant(), mesh,
        IOobject::MUST_READ, IOobject::NO_WRITE
    )
);
const dimensionedScalar mu
(
    "mu", dimPressure*dimTime, transportProperties.get<scalar>("mu")
);
const dimensionedScalar ct
(
    "ct", inv(dimPressure), transportProperties.get<scalar>("ct")
);

// Face coefficient of the two-point flux: the harmonic average of the normal
// permeabilities weighted by the centre-to-face distances, divided by mu, expressed so
// that Gauss linear uncorrected reproduces T = A / (d_o/k_o + d_n/k_n) / mu exactly
// on an orthogonal mesh (gamma_f |Sf| / |d| with |d| = d_o + d_n).
surfaceScalarField Tf
(
    IOobject("Tf", runTime.timeName(), mesh, IOobject::NO_READ, IOobject::NO_WRITE),
    mesh,
    dimensionedScalar(dimArea/(dimPressure*dimTime), Zero)
);
{
    const labelUList& own = mesh.owner();
    const labelUList& nei = mesh.neighbour();
    const vectorField& C = mesh.C().primitiveField();
    const vectorField& Cf = mesh.Cf().primitiveField();
    const vectorField& Sf = mesh.Sf().primitiveField();
    const scalarField& magSf = mesh.magSf().primitiveField();
    const vectorField& k = K.primitiveField();
    auto normalK = [](const vector& kd, const vector& n)
    {
        return sqr(n.x())*kd.x() + sqr(n.y())*kd.y() + sqr(n.z())*kd.z();
    };
    scalarField& tf = Tf.primitiveFieldRef();
    forAll(own, facei)
    {
        const vector n = Sf[facei]/magSf[facei];
        const label o = own[facei];
        const label c = nei[facei];
        const scalar dO = mag((Cf[facei] - C[o]) & n);
        const scalar dN = mag((C[c] - Cf[facei]) & n);
        const scalar kO = normalK(k[o], n);
        const scalar kN = normalK(k[c], n);
        // A zero permeability on either side closes the face (as in the built-in).
        tf[facei] =
            (kO > 0 && kN > 0) ? (dO + dN)/(dO/kO + dN/kN)/mu.value() : 0;
    }
    forAll(Tf.boundaryField(), patchi)
    {
        fvsPatchScalarField& pf = Tf.boundaryFieldRef()[patchi];
        const fvPatch& patch = mesh.boundary()[patchi];
        const labelUList& fc = patch.faceCells();
        const vectorField& pSf = mesh.Sf().boundaryField()[patchi];
        const scalarField& pmag = mesh.magSf().boundaryField()[patchi];
        if (patch.coupled())
        {
            // A processor boundary face is an internal face of the undecomposed mesh:
            // the same harmonic average, with the neighbour's permeability and centre
            // from the other processor (delta: this cell's centre to the neighbour's).
            const vectorField& pCf = mesh.Cf().boundaryField()[patchi];
            const vectorField kNbr(K.boundaryField()[patchi].patchNeighbourField());
            const vectorField delta(patch.delta());
            forAll(pf, i)
            {
                const vector n = pSf[i]/pmag[i];
                const scalar dO = mag((pCf[i] - C[fc[i]]) & n);
                const scalar dN = mag((delta[i] - (pCf[i] - C[fc[i]])) & n);
                const scalar kO = normalK(k[fc[i]], n);
                const scalar kN = normalK(kNbr[i], n);
                pf[i] = (kO > 0 && kN > 0) ? (dO + dN)/(dO/kO + dN/kN)/mu.value() : 0;
            }
            continue;
        }
        forAll(pf, i)
        {
            pf[i] = normalK(k[fc[i]], pSf[i]/pmag[i])/mu.value();
        }
    }
}

// Storage coefficient phi c_t (1/Pa).
const volScalarField::Internal storage("storage", porosity()*ct);
